"""The page-1 sketch of the derivations that are not planar linkages (the serial arms, the
robots, the Scott-Russell block): a TikZ drawing of a multibody system at its reference
configuration (every joint coordinate zero: an arm at q = 0, a robot at the first pose of
its trajectory), taken from the MultibodySystem the SDFormat files are printed from.

A body of role `link` is drawn as a bar (a plate with three or more points) through its
joints and loop-closure points; revolute joints are pins, those on the ground pivots,
prismatic joints slider boxes along their axes; counterweights are filled discs on an arm
from the nearest point of their carrier, counter-rotating discs rings. Every part is named,
its label placed by compiler/emit/sketch_labels.py. A spatial system (a joint axis not
along z) is drawn in an oblique projection, a planar one on the x-y plane. The styles are
the linkage sketch's (templates/derivation.tex.j2), repeated in SKETCH_PREAMBLE."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from compiler.emit.escape import fmt
from compiler.emit.latex_sketch import (
    ARM_HALF,
    GEAR_RADIUS,
    LINK_HALF,
    PIN_RADIUS,
    SLIDER_RADIUS,
    _coord,
    _direction,
    _pivot_box,
)
from compiler.emit.sketch_labels import (
    Box,
    Circle,
    Obstacle,
    Placed,
    Request,
    Segment,
    _extent,
    place,
)
from compiler.emit.tex import Tex
from compiler.ir.multibody import WORLD, MbJoint, MultibodySystem, RigidBody

SKETCH_PREAMBLE = r"""\usepackage{tikz}
\tikzset{
  link/.style={line width=1.8pt, line cap=round, draw=black!80},
  plate/.style={line width=1.4pt, line join=round, draw=black!80, fill=black!10},
  arm/.style={line width=1.1pt, line cap=round, draw=red!55!black},
  guide/.style={line width=0.9pt, draw=black!70},
  slider/.style={draw=black!80, line width=1.1pt, fill=white, minimum width=9mm,
    minimum height=5mm, inner sep=0pt},
  pin/.style={draw=black, line width=0.7pt, fill=white},
  counterweight/.style={fill=red!65!black, draw=red!40!black, line width=0.4pt},
  gear/.style={draw=blue!60!black, line width=1.2pt, fill=blue!10},
  lbl/.style={font=\scriptsize, inner sep=1.5pt, text=black!75},
  leader/.style={line width=0.3pt, draw=black!45},
  pivot/.pic={
    \draw[line width=0.7pt, fill=black!5] (0,0) -- (-2.2mm,-3.6mm) -- (2.2mm,-3.6mm) -- cycle;
    \draw[line width=0.7pt] (-3.4mm,-3.6mm) -- (3.4mm,-3.6mm);
    \foreach \x in {-2.6,-1.3,0,1.3,2.6}
      \draw[line width=0.35pt] (\x mm+0.6mm,-3.6mm) -- ++(-1.1mm,-1.1mm);
  },
}"""

_DISC_MM = 3.0  # radius of the heaviest counterweight's disc
_DISC_MIN_MM = 0.9  # the lightest drawn (a robot's leg counterweights are 1/30 of the idler's)
# label offsets (cm) beyond the linkage sketch's: an arm at q = 0 is a straight chain with
# its discs stacked at the joints, and some labels stand well above or below it
OFFSETS = (0.0, 0.15, 0.35, 0.6, 0.9, 1.3, 1.8, 2.3, 2.8, 3.3)
_SAME = 1e-6  # m: two points closer than this are one
# what a picture draws, by kind (templates/derivation_picture.tex.j2 draws them in this
# order: guides under links, pins and labels on top)
_DRAWN = (
    *("guides", "plates", "bars", "arms", "sliders", "pivots", "discs", "gears", "pins"),
    *("leaders", "labels"),
)


@dataclass(frozen=True)
class SystemSketch:
    """One picture: what it draws (TikZ coordinates and paths, by kind of part, as the
    linkage sketch's) and, for the layout tests, its label boxes and everything drawn
    (page cm)."""

    name: str
    drawing: dict[str, object]  # what templates/derivation_picture.tex.j2 draws (its `pic`)
    placed: list[Placed]
    obstacles: list[Obstacle]
    parts: frozenset[str]  # the names the picture must show (a label may name several,
    # separated by ", ": concentric discs)


def _spatial(s: MultibodySystem) -> bool:
    """A joint axis off the z direction in the world: the system is not planar in x-y."""
    for j in s.joints:
        if j.kind == "weld":
            continue
        axis = s.body(j.child).pose.rotation() @ np.array(j.axis)
        if j.kind == "revolute" and abs(abs(axis[2]) - 1.0) > 1e-9:
            return True
    return False


def _projector(spatial: bool):  # type: ignore[no-untyped-def]
    """World point (m) to the drawing plane (m): x-y, or for a spatial system an oblique
    view (x to the right, z up, y receding at 30 degrees, foreshortened by half)."""
    if not spatial:
        return lambda p: complex(float(p[0]), float(p[1]))
    c, s = 0.5 * math.cos(math.radians(30)), 0.5 * math.sin(math.radians(30))
    return lambda p: complex(float(p[0]) + c * float(p[1]), float(p[2]) + s * float(p[1]))


def _world(s: MultibodySystem, body: str, local: tuple[float, float, float]) -> np.ndarray:
    b = s.body(body)
    return np.array(b.pose.position) + b.pose.rotation() @ np.array(local)


def _geometry(s: MultibodySystem) -> dict[str, list[np.ndarray]]:
    """Every link's drawn points (world): its frame origin where that is on the chain, the
    joints it carries, the loop-closure points on it, in a fixed order."""
    roles = {b.name: b.role for b in s.bodies}
    pts: dict[str, list[np.ndarray]] = {b.name: [] for b in s.bodies if b.role == "link"}

    def add(body: str, p: np.ndarray) -> None:
        if body in pts and all(np.linalg.norm(p - q) > _SAME for q in pts[body]):
            pts[body].append(p)

    for j in s.joints:
        if j.kind == "weld" or roles.get(j.child) != "link":
            continue
        at = _world(s, j.child, j.origin)
        add(j.child, at)
        add(j.parent, at)
    for lc in s.loop_closures:
        add(lc.body_a, _world(s, lc.body_a, lc.point_a))
        add(lc.body_b, _world(s, lc.body_b, lc.point_b))
    for name in pts:  # the distal frame of a serial link (DH), when it is not on the link yet
        if len(pts[name]) < 2:
            add(name, np.array(s.body(name).pose.position))
    return pts


def sketch_points(s: MultibodySystem, proj) -> list[complex]:  # type: ignore[no-untyped-def]
    out = [proj(p) for ps in _geometry(s).values() for p in ps]
    out += [proj(_world(s, b.name, b.com)) for b in s.bodies if b.role in ("counterweight", "disc")]
    return out


def _hull_order(zs: list[complex]) -> list[complex]:
    c = sum(zs, 0j) / len(zs)
    return sorted(zs, key=lambda z: (math.atan2((z - c).imag, (z - c).real), z.real))


def _sketch(  # type: ignore[no-untyped-def]
    s: MultibodySystem, proj, paper, frame: Box, name_joints: bool
) -> SystemSketch:
    """What the picture of `s` draws: its bodies, then per joint what its child is (a counterweight,
    a disc, a slider, a pin), the cut joints, and the labels placed clear of it all."""
    d = _SystemDrawing(s, proj, paper, name_joints)
    d.bodies()
    ground = {WORLD} | {b.name for b in s.bodies if b.role == "ground"}
    m_max = max((b.mass for b in s.bodies if b.role == "counterweight"), default=1.0)
    for j in s.joints:
        child = s.body(j.child)
        at = d.pg(_world(s, j.child, j.origin))
        if child.role == "counterweight":
            d.counterweight(j, child, m_max)
        elif child.role == "disc":
            d.disc(child, at)
        elif j.kind == "prismatic":
            d.slider(j, child, at, j.parent in ground)
        elif j.kind == "revolute":
            d.pin(j.name, at, j.parent in ground)
    for lc in s.loop_closures:  # a cut revolute joint (a loop closed on the platform, the
        # slider): a pin where the two points meet
        d.cut_pin(lc.name, d.pg(_world(s, lc.body_a, lc.point_a)))
    draw = d.draw
    placed = _place_labels(d.joint_req, d.cw_req, d.body_req, d.obstacles, frame)
    for p in placed:
        if p.far:
            a, b = p.leader()
            draw["leaders"].append(Tex(f"{_coord(a)} -- {_coord(b)}"))
        draw["labels"].append({"at": _coord(p.box.centre), "text": p.text})
    drawing: dict[str, object] = {"name": s.name, "com": None, "drivers": [], **draw}
    return SystemSketch(s.name, drawing, placed, d.obstacles, frozenset(d.parts))


def _place_labels(
    joint_req: list[Request],
    cw_req: list[Request],
    body_req: list[Request],
    obstacles: list[Obstacle],
    frame: Box,
) -> list[Placed]:
    """The placer is greedy: of a few fixed orders of the labels, the first that places
    the most labels clean (deterministic)."""
    orders = (
        joint_req + cw_req + body_req,
        joint_req + body_req + cw_req,
        body_req + joint_req + cw_req,
        cw_req + joint_req + body_req,
    )
    placed: list[Placed] = []
    worst = len(joint_req + cw_req + body_req) + 1
    for reqs in orders:
        trial = place(reqs, obstacles, frame, OFFSETS)
        unclean = sum(1 for p in trial if not p.clean)
        if unclean < worst:
            placed, worst = trial, unclean
        if unclean == 0:
            break
    return placed


class _SystemDrawing:
    """What one system's picture draws, its obstacles and label requests (page cm)."""

    def __init__(self, s: MultibodySystem, proj, paper, name_joints: bool):  # type: ignore[no-untyped-def]
        self.s, self.proj, self.paper, self.name_joints = s, proj, paper, name_joints
        self.draw: dict[str, list[object]] = {k: [] for k in _DRAWN}
        self.obstacles: list[Obstacle] = []
        self.body_req: list[Request] = []
        self.joint_req: list[Request] = []
        self.cw_req: list[Request] = []
        self.parts: set[str] = set()
        self.rings: list[complex] = []
        self.disc_req: set[int] = set()  # the indices of cw_req that name discs
        self.geo = _geometry(s)
        self.all_pts = [self.pg(p) for ps in self.geo.values() for p in ps]
        self.centre = sum(self.all_pts, 0j) / max(len(self.all_pts), 1)

    def pg(self, p: np.ndarray) -> complex:
        return complex(self.paper(self.proj(p)))

    def bodies(self) -> None:
        """Plates (three or more points, their label inside) and bars (beside them)."""
        for name, ps in self.geo.items():
            zs = [self.pg(p) for p in ps]
            self.parts.add(name)
            if len(zs) > 2:
                ring = _hull_order(zs)
                path = " -- ".join(_coord(z) for z in ring)
                self.draw["plates"].append(Tex(f"{path} -- cycle"))
                for a, b in zip(ring, ring[1:] + ring[:1], strict=True):
                    self.obstacles.append(Segment(a, b, LINK_HALF))
                inside = tuple((z + sum(zs, 0j) / len(zs)) / 2 for z in ring)
                self.body_req.insert(
                    0, Request(name, sum(zs, 0j) / len(zs), 0.0, 90.0, also=inside)
                )
                continue
            if len(zs) == 1:  # a body that reaches no other point: a short stub
                zs = [zs[0], zs[0] + 0.3]
            a, b = zs
            self.draw["bars"].append(Tex(f"{_coord(a)} -- {_coord(b)}"))
            self.obstacles.append(Segment(a, b, LINK_HALF))
            mid = (a + b) / 2
            n = 1j * (b - a)
            if ((mid - self.centre) * n.conjugate()).real < 0:
                n = -n
            along = tuple(a + t * (b - a) for t in (0.3, 0.7, 0.15, 0.85))
            self.body_req.append(Request(name, mid, LINK_HALF, _direction(n), also=along))

    def counterweight(self, j: MbJoint, child: RigidBody, m_max: float) -> None:
        """A disc (area proportional to its mass) on an arm from its carrier's nearest point."""
        at = self.pg(_world(self.s, j.child, j.origin))
        cw = self.pg(_world(self.s, j.child, child.com))
        carrier = [self.pg(p) for p in self.geo.get(j.parent, [])] or [at]
        near = min(carrier, key=lambda z: (abs(z - cw), z.real, z.imag))
        r_cm = max(_DISC_MM * math.sqrt(child.mass / m_max), _DISC_MIN_MM) / 10
        self.draw["arms"].append(Tex(f"{_coord(near)} -- {_coord(cw)}"))
        self.draw["discs"].append({"at": _coord(cw), "radius": Tex(fmt(r_cm, 4))})
        self.obstacles += [Segment(near, cw, ARM_HALF), Circle(cw, r_cm)]
        self.cw_req.append(Request(child.name, cw, r_cm, _direction(cw - near)))
        self.parts.add(child.name)

    def disc(self, child: RigidBody, at: complex) -> None:
        """A gear ring; concentric discs (an arm's discs on one axle) share one label."""
        inner = sum(1 for z in self.rings if abs(z - at) < 1e-6)  # concentric rings before
        r = GEAR_RADIUS + 0.09 * inner
        self.rings.append(at)
        self.draw["gears"].append({"at": _coord(at), "radius": Tex(fmt(r, 4))})
        self.obstacles.append(Circle(at, r))
        cw_req = self.cw_req
        stack = [k for k, q in enumerate(cw_req) if q.anchor == at and k in self.disc_req]
        if stack:
            q = cw_req[stack[0]]
            cw_req[stack[0]] = Request(f"{q.text}, {child.name}", at, r, q.prefer)
        else:
            self.disc_req.add(len(cw_req))
            cw_req.append(Request(child.name, at, r, _direction(at - self.centre)))
        self.parts.add(child.name)

    def slider(self, j: MbJoint, child: RigidBody, at: complex, on_ground: bool) -> None:
        """A slider block along the axis (a small square when seen end on), and for a
        ground guide the guide spanning the projections of everything drawn on it."""
        axis = child.pose.rotation() @ np.array(j.axis)
        tip = self.pg(_world(self.s, j.child, j.origin) + 0.1 * axis)
        end_on = abs(tip - at) < 1e-3  # along the line of sight: a small square
        rot = 0.0 if end_on else _direction(tip - at)
        rotate = Tex(fmt(round(rot, 6), 6))
        self.draw["sliders"].append({"at": _coord(at), "rotate": rotate, "end_on": end_on})
        radius = 0.17 if end_on else SLIDER_RADIUS
        if on_ground and not end_on:
            u = (tip - at) / abs(tip - at)
            ts = [((z - at) * u.conjugate()).real for z in self.all_pts]
            lo_t, hi_t = min(ts), max(ts)
            pad = 0.1 * (hi_t - lo_t) + SLIDER_RADIUS
            g0, g1 = at + (lo_t - pad) * u, at + (hi_t + pad) * u
            self.draw["guides"].append(Tex(f"{_coord(g0)} -- {_coord(g1)}"))
            self.obstacles.append(Segment(g0, g1, ARM_HALF))
        self.obstacles.append(Circle(at, radius))
        if self.name_joints:
            self.joint_req.append(Request(j.name, at, radius, rot + 90.0))
            self.parts.add(j.name)

    def pin(self, name: str, at: complex, on_ground: bool) -> None:
        if on_ground:
            self.draw["pivots"].append(_coord(at))
            self.obstacles.append(_pivot_box(at))
            prefer = 135.0 if (at - self.centre).real < 0 else 45.0
        else:
            prefer = _direction(at - self.centre)
        self.draw["pins"].append(_coord(at))
        self.obstacles.append(Circle(at, PIN_RADIUS))
        if self.name_joints:
            self.joint_req.append(Request(name, at, PIN_RADIUS, prefer))
            self.parts.add(name)

    def cut_pin(self, name: str, at: complex) -> None:
        self.draw["pins"].append(_coord(at))
        self.obstacles.append(Circle(at, PIN_RADIUS))
        if self.name_joints:
            self.joint_req.append(Request(name, at, PIN_RADIUS, _direction(at - self.centre)))
            self.parts.add(name)


def system_sketches(systems: list[MultibodySystem]) -> tuple[str, list[SystemSketch]]:
    """The pictures of `systems` at one scale, each fitting a half-width column (about
    7 cm x 6 cm) when there are two or more, else 14 cm x 10 cm; returns
    the bounding box (TikZ) they share and the pictures. The joints are named in the first
    picture only (they stand at the same places in the others, which name the links and
    the parts the balancing added)."""
    width_cm, height_cm = (5.8, 5.2) if len(systems) > 1 else (12.5, 9.0)
    proj = _projector(any(_spatial(s) for s in systems))
    pts = [z for s in systems for z in sketch_points(s, proj)]
    xs, ys = [z.real for z in pts], [z.imag for z in pts]
    width = max(max(xs) - min(xs), 1e-3)
    height = max(max(ys) - min(ys), 1e-3)
    cm_per_m = float(f"{min(width_cm / width, height_cm / height):.4g}")
    # the drawing centred in the whole width_cm x height_cm, so that a flat chain (an arm
    # stretched out at q = 0) leaves its labels room above and below it
    shift = complex(width_cm - width * cm_per_m, height_cm - height * cm_per_m) / 2
    corner = complex(min(xs), min(ys))

    def paper(z: complex) -> complex:
        return (z - corner) * cm_per_m + shift

    margin = 1.05
    lo = complex(-margin, -margin)
    hi = complex(width_cm + margin, height_cm + margin)
    frame = Box(lo.real, lo.imag, hi.real, hi.imag)
    pics = [_sketch(s, proj, paper, frame, k == 0) for k, s in enumerate(systems)]
    # the bounding box shrunk to what is drawn (a flat chain leaves the frame half empty)
    used = [_extent(o) for pic in pics for o in pic.obstacles]
    used += [pic_p.box for pic in pics for pic_p in pic.placed]
    lo = complex(
        max(lo.real, min(b.x0 for b in used) - 0.1), max(lo.imag, min(b.y0 for b in used) - 0.1)
    )
    hi = complex(
        min(hi.real, max(b.x1 for b in used) + 0.1), min(hi.imag, max(b.y1 for b in used) + 0.1)
    )
    box = f"{_coord(lo)} rectangle {_coord(hi)}"
    return box, pics


def figure(systems: list[MultibodySystem], caption: Tex) -> dict[str, object]:
    """What templates/derivation_figure.tex.j2 prints: the systems' pictures at one scale
    and the caption (LaTeX)."""
    box, pics = system_sketches(systems)
    return {
        "unit": Tex("1cm"),
        "box": Tex(box),
        "width": "0.49" if len(pics) > 1 else "0.98",
        "pics": [p.drawing for p in pics],
        "caption": caption,
    }


def sketch_figure(systems: list[MultibodySystem], caption: str) -> list[str]:
    """LaTeX lines of the figure (templates/derivation_figure.tex.j2), for an emitter that
    writes its document in Python; `caption` is LaTeX."""
    from compiler.emit.latex import _environment

    template = _environment().get_template("derivation_figure.tex.j2")
    return template.render(sketch=figure(systems, Tex(caption))).split("\n")


def view(systems: list[MultibodySystem]) -> str:
    """The caption's words for the projection `sketch_figure` uses."""
    if any(_spatial(s) for s in systems):
        return "in an oblique view (x to the right, z up, y receding at 30 degrees)"
    return "seen along z (the x-y plane)"


LEGEND = (
    "Bars and plates are links, triangles ground pivots, white circles revolute joints, boxes "
    "prismatic joints (along the box's long side; a small square: along the line of sight); "
    "red discs are counterweights (area proportional to mass, at least 0.9 mm in radius) on "
    "their arms, blue rings "
    "counter-rotating discs (concentric rings: discs on one axle, named by one label)."
)
