"""The Meshcat scene of `balance view`: every design stage side by side, animated over one
cycle, with its shaking force, shaking moment and centre of mass; exported as one static
HTML page (`Meshcat.StaticHtml()`: three.js, meshcat and the recorded animation inline).

Each stage's SDFormat is drawn by Drake's own `MeshcatVisualizer` (illustration geometry)
under /stages/<stage>, shifted along x so the stages stand left to right in the record's
order; the animation is recorded by publishing the closed joint states at the frame times.
The marks, under /marks/<stage> with the same shift:

- the shaking force (the force the mechanism applies to its frame) as an arrow from the
  world origin of the stage (the frame's reference point), its length proportional to
  |F|, one scale for every stage: the largest peak over the stages is `ARROW` times the
  stage spacing;
- the shaking moment about that point as a flat disc around it, its radius proportional to
  |M|, one scale likewise, violet when M_z >= 0 (counter-clockwise seen from +z), orange
  when clockwise;
- the centre of mass of the whole mechanism as a sphere, and its path over the cycle.

Meshcat serves on a localhost port while the scene is built (nothing connects to it).
pydrake is imported lazily.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compiler.view.motion import ViewMotion
from compiler.view.sticks import draw_sticks, largest_mass, pose

R = NDArray[np.float64]
CYCLE = 4.0  # seconds of playback for one cycle
ARROW = 0.45  # the largest force arrow, as a fraction of the stage spacing
DISC = 0.3  # the largest moment disc radius, likewise
FORCE_RGBA = (0.85, 0.1, 0.1, 1.0)
MOMENT_RGBA = (0.45, 0.2, 0.75, 0.35)  # counter-clockwise (M_z >= 0)
MOMENT_CW_RGBA = (0.95, 0.55, 0.1, 0.4)  # clockwise
COM_RGBA = (0.05, 0.35, 0.85, 1.0)
# counterweights and counter-rotation discs (the emitters' visual names) are drawn
# translucent, so the links and joints behind them stay visible
TRANSLUCENT = ("__cw", "disc")
TRANSLUCENT_ALPHA = 0.45
MARK_Z = 0.04  # marks drawn this far above the mechanism's plane (m), scaled by the size


@dataclass(frozen=True)
class Layout:
    offsets: tuple[float, ...]  # x shift of each stage (m)
    spacing: float  # distance between neighbouring stages (m)
    size: float  # the largest extent of one stage (m)
    width: float  # x extent of one stage (m)
    height: float  # y extent (m)
    x_mid: float  # middle of one stage's x extent, before its shift (m)
    top: float  # the largest y (m)
    center: tuple[float, float, float]  # the middle of the whole scene
    force_scale: float  # m of arrow per N
    moment_scale: float  # m of disc radius per N m


def body_extent(motion: ViewMotion) -> tuple[R, R]:
    """(lower, upper) corners of every body origin and centre of mass over the cycle."""
    from compiler.verify.file_check import load_plant

    pts = []
    for st in motion.stages:
        plant, _ = load_plant(st.sdf)
        ctx = plant.CreateDefaultContext()
        bodies = [plant.get_body(i) for i in plant.GetBodyIndices(_instance(plant))]
        for k in range(st.q.shape[0]):
            plant.SetPositions(ctx, st.q[k])
            for b in bodies:
                pts.append(plant.EvalBodyPoseInWorld(ctx, b).translation())
        pts.extend(st.com)
    arr = np.array(pts)
    return arr.min(axis=0), arr.max(axis=0)


def _instance(plant: Any) -> Any:
    from pydrake.multibody.tree import ModelInstanceIndex

    return ModelInstanceIndex(plant.num_model_instances() - 1)


def layout(motion: ViewMotion) -> Layout:
    lo, hi = body_extent(motion)
    width = float(hi[0] - lo[0])
    size = max(float(np.max(hi - lo)), 1e-3)
    spacing = max(width, 0.5 * size) * 1.6 + 0.2 * size
    n = len(motion.stages)
    offsets = tuple(spacing * i for i in range(n))
    peak_f = max(st.peak_force for st in motion.stages)
    peak_m = max(st.peak_moment for st in motion.stages)
    cx = 0.5 * (float(lo[0]) + float(hi[0])) + 0.5 * (offsets[-1] - offsets[0])
    cy = 0.5 * (float(lo[1]) + float(hi[1]))
    return Layout(
        offsets,
        spacing,
        size,
        width,
        float(hi[1] - lo[1]),
        0.5 * (float(lo[0]) + float(hi[0])),
        float(hi[1]),
        (cx, cy, 0.0),
        ARROW * spacing / peak_f if peak_f > 0 else 0.0,
        DISC * spacing / peak_m if peak_m > 0 else 0.0,
    )


def build_html(motion: ViewMotion) -> tuple[str, Layout]:
    """The static page of the animated scene (Meshcat's HTML, before our overlay): one
    cycle in `CYCLE` seconds of playback."""
    from pydrake.geometry import Meshcat, MeshcatParams

    lay = layout(motion)
    drake_log = logging.getLogger("drake")
    level = drake_log.level
    drake_log.setLevel(logging.WARNING)  # "Meshcat listening for connections at ..."
    try:
        # port 0: an ephemeral port the OS picks (the page never connects to it), so a
        # machine with 7000-7999 busy still builds the page
        meshcat = Meshcat(MeshcatParams(host="localhost", port=0))
    finally:
        drake_log.setLevel(level)
    meshcat.SetProperty("/Grid", "visible", False)
    meshcat.SetProperty("/Axes", "visible", False)
    frames = motion.t.size
    fps = frames / CYCLE
    times = np.arange(frames) / fps
    meshcat.SetProperty("/Background", "top_color", [1.0, 1.0, 1.0])
    meshcat.SetProperty("/Background", "bottom_color", [0.92, 0.93, 0.95])
    m_max = largest_mass([st.sdf for st in motion.stages])
    meshcat.StartRecording(fps, False)
    for i, st in enumerate(motion.stages):
        _draw_stage(
            meshcat, f"/stages/{st.stage}", st.sdf, st.q, times, lay.offsets[i], lay.spacing, m_max
        )
        meshcat.SetTransform(f"/marks/{st.stage}", _shift(lay.offsets[i]))
        _draw_marks(meshcat, f"/marks/{st.stage}", st, times, lay)
    meshcat.StopRecording()
    anim = meshcat.get_mutable_recording()
    anim.set_loop_mode(anim.LoopMode.kLoopRepeat)
    anim.set_repetitions(1_000_000)
    anim.set_autoplay(True)
    meshcat.PublishRecording()
    _camera(meshcat, lay, len(motion.stages))
    html = meshcat.StaticHtml()
    del meshcat
    return html, lay


def _shift(x: float) -> Any:
    return pose([x, 0.0, 0.0])


def _draw_stage(
    meshcat: Any, prefix: str, sdf: str, q: R, times: R, shift: float, size: float, m_max: float
) -> None:
    """The stage's geometry (Drake's MeshcatVisualizer) and its bodies' poses at the frame
    times, shifted by `shift` along x (recorded into the pose itself: a transform of the
    visualizer's prefix path does not move the geometry in the exported page)."""
    from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams, Role
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
    from pydrake.systems.framework import DiagramBuilder

    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
    parser = Parser(plant)
    parser.SetStrictParsing()
    parser.AddModelsFromString(sdf, "sdf")
    plant.Finalize()
    params = MeshcatVisualizerParams()
    params.prefix = prefix  # absolute: a relative prefix goes under /drake
    params.role = Role.kIllustration
    params.delete_on_initialization_event = False
    params.enable_alpha_slider = False
    vis = MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat, params)
    diagram = builder.Build()
    ctx = diagram.CreateDefaultContext()
    plant_ctx = plant.GetMyMutableContextFromRoot(ctx)
    plant.SetPositions(plant_ctx, q[0])
    vis.ForcedPublish(vis.GetMyContextFromRoot(ctx))  # the objects, at the first frame
    inspector = scene_graph.model_inspector()
    frames = []  # (meshcat path of the body's geometry frame, body)
    for index in plant.GetBodyIndices(_instance(plant)):
        body = plant.get_body(index)
        frame_id = plant.GetBodyFrameIdIfExists(index)
        if frame_id is None or not inspector.NumGeometriesForFrame(frame_id):
            continue
        name = inspector.GetName(frame_id).replace("::", "/")
        frames.append((f"{prefix}/{name}", body))
        for g in inspector.GetGeometries(frame_id, Role.kIllustration):
            g_name = inspector.GetName(g)
            if any(tag in g_name.rsplit("::", 1)[-1] for tag in TRANSLUCENT):
                g_path = f"{prefix}/{name}/{g_name.replace('::', '/')}"
                meshcat.SetProperty(g_path, "modulated_opacity", TRANSLUCENT_ALPHA)
    if not frames:  # no illustration geometry in the file: a stick figure
        frames = draw_sticks(meshcat, prefix, plant, _instance(plant), sdf, size, m_max)
    x_shift = _shift(shift)
    for k in range(q.shape[0]):
        plant.SetPositions(plant_ctx, q[k])
        for path, body in frames:
            x_wb = x_shift.multiply(plant.EvalBodyPoseInWorld(plant_ctx, body))
            meshcat.SetTransform(path, x_wb, float(times[k]))


def _rgba(c: tuple[float, float, float, float]) -> Any:
    from pydrake.geometry import Rgba

    return Rgba(*c)


def _draw_marks(meshcat: Any, root: str, st: Any, times: R, lay: Layout) -> None:
    from pydrake.geometry import Cylinder, MeshcatCone, Sphere
    from pydrake.math import RotationMatrix

    s = lay.spacing
    z = MARK_Z * s
    shaft_r, head_l = 0.006 * s, 0.05 * s
    # the force arrow: a unit shaft along +z of its node (scaled to |F|), a cone at the tip
    meshcat.SetObject(f"{root}/force/shaft", Cylinder(shaft_r, 1.0), _rgba(FORCE_RGBA))
    meshcat.SetTransform(f"{root}/force/shaft", pose([0.0, 0.0, 0.5]))
    meshcat.SetObject(
        f"{root}/force_head/cone",
        MeshcatCone(head_l, 2.5 * shaft_r, 2.5 * shaft_r),
        _rgba(FORCE_RGBA),
    )
    meshcat.SetTransform(
        f"{root}/force_head/cone",
        pose([0, 0, head_l], RotationMatrix.MakeXRotation(math.pi)),
    )
    # the moment discs (radius 1, scaled to |M|; one colour per sense about +z, the
    # other scaled to nothing) and the centre of mass
    for sense, rgba in (("ccw", MOMENT_RGBA), ("cw", MOMENT_CW_RGBA)):
        meshcat.SetObject(f"{root}/moment_{sense}/disc", Cylinder(1.0, 0.002 * s), _rgba(rgba))
        meshcat.SetTransform(f"{root}/moment_{sense}", pose([0.0, 0.0, 0.5 * z]))
    meshcat.SetObject(f"{root}/com/ball", Sphere(0.015 * s), _rgba(COM_RGBA))
    meshcat.SetLine(
        f"{root}/com_path",
        np.ascontiguousarray((st.com + [0.0, 0.0, z]).T),
        2.0,
        _rgba(COM_RGBA),
    )
    meshcat.SetObject(f"{root}/frame_point", Sphere(0.01 * s), _rgba(FORCE_RGBA))
    meshcat.SetTransform(f"{root}/frame_point", pose([0.0, 0.0, z]))
    tiny = 1e-6
    for k, tk in enumerate(times):
        tk = float(tk)
        f = st.force[k]
        length = float(np.linalg.norm(f)) * lay.force_scale
        rot = _along(f)
        meshcat.SetTransform(f"{root}/force", pose([0.0, 0.0, z], rot), tk)
        meshcat.SetProperty(f"{root}/force", "scale", [1.0, 1.0, max(length, tiny)], tk)
        head = min(1.0, length / head_l) if head_l > 0 else 0.0
        tip = rot.multiply(np.array([0.0, 0.0, max(length - head * head_l, 0.0)]))
        meshcat.SetTransform(f"{root}/force_head", pose([tip[0], tip[1], tip[2] + z], rot), tk)
        meshcat.SetProperty(f"{root}/force_head", "scale", [max(head, tiny)] * 3, tk)
        radius = float(np.linalg.norm(st.moment[k])) * lay.moment_scale
        ccw = st.moment[k][2] >= 0.0
        for sense, on in (("ccw", ccw), ("cw", not ccw)):
            r = max(radius, tiny) if on else tiny
            meshcat.SetProperty(f"{root}/moment_{sense}", "scale", [r, r, 1.0], tk)
        c = st.com[k]
        meshcat.SetTransform(f"{root}/com", pose([c[0], c[1], c[2] + z]), tk)


def _along(f: R) -> Any:
    """The rotation taking +z to the direction of `f` (identity for f = 0)."""
    from pydrake.math import RotationMatrix

    n = float(np.linalg.norm(f))
    if n == 0.0:
        return RotationMatrix()
    d = f / n
    yaw = math.atan2(d[1], d[0])
    pitch = math.acos(max(-1.0, min(1.0, d[2])))  # from +z
    return RotationMatrix.MakeZRotation(yaw).multiply(RotationMatrix.MakeYRotation(pitch))


def _camera(meshcat: Any, lay: Layout, n: int) -> None:
    cx, cy, _ = lay.center
    # the default camera: 75 degrees vertical field of view; the row of stages fills
    # about 80 % of a 16:9 window's width (or of its height, with the labels above)
    width = lay.spacing * (n - 1) + lay.width
    half = math.tan(math.radians(75.0) / 2.0)
    dist = max(width / (2.0 * 0.8 * half * 16.0 / 9.0), 1.6 * lay.height / (2.0 * 0.8 * half))
    dist = max(dist, 0.5 * lay.spacing)
    # aim below the scene's middle so that it sits above the legend (the page's lower
    # quarter): 0.2 dist is about 13 % of the visible height
    ty = cy - 0.2 * dist
    meshcat.SetCameraPose(np.array([cx, ty - 0.25 * dist, dist]), np.array([cx, ty, 0.0]))
