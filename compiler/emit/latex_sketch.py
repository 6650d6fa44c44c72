"""The mechanism sketch of derivation.tex: a TikZ drawing of the original and the balanced
design at the initial configuration (links, pins, guides, counterweights, labels, the
input arrow, the centre of mass), in page centimetres."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from compiler.emit.escape import fmt
from compiler.emit.sketch_labels import (
    Box,
    Circle,
    Obstacle,
    Placed,
    Request,
    Segment,
    arc_points,
    hits,
    place,
)
from compiler.emit.tex import Tex
from compiler.ir.mechanism import GROUND, Mechanism
from compiler.kinematics import Motion
from compiler.kinematics.trajectory import initial_motion

# ---- the schematic --------------------------------------------------------------------


def _coord(z: complex) -> Tex:
    """TikZ coordinate (cm on the page); round-off below 1e-6 cm is dropped, so noise
    cannot change the file."""
    return Tex(f"({fmt(_snap(z.real), 6)},{fmt(_snap(z.imag), 6)})")


def _snap(x: float) -> float:
    return 0.0 if abs(x) < 1e-9 else round(x, 6)


@dataclass(frozen=True)
class _Sketch:
    name: str
    bars: list[Tex]  # TikZ paths, drawn as links
    plates: list[Tex]  # closed paths: bodies with three or more points
    arms: list[Tex]  # counterweight arms
    pivots: list[Tex]  # ground pivot positions
    guides: list[Tex]  # slider guide segments
    sliders: list[dict[str, object]]  # at, rotate, end_on (False: drawn along its guide)
    pins: list[Tex]  # revolute joint positions
    discs: list[dict[str, Tex]]  # counterweights: at, radius
    gears: list[dict[str, Tex]]  # counter-rotating discs: at, radius
    labels: list[dict[str, object]]  # at (the label box's centre), text
    leaders: list[Tex]  # thin lines from a far label to what it names
    drivers: list[dict[str, Tex]]  # every input joint: at, start, end (arrow arc, degrees)
    com: Tex  # the whole mechanism's centre of mass
    placed: list[Placed]  # the label boxes (page cm), for the layout tests
    obstacles: list[Obstacle]  # everything drawn that a label must not cover (page cm)


def _world(motion: Motion, body: str, p: tuple[float, float]) -> complex:
    pos, _, _ = motion[body].point(complex(p[0], p[1]))
    return complex(pos[0])


def _sketch_points(mech: Mechanism, motion: Motion) -> list[complex]:
    pts = [_world(motion, b.name, p) for b in mech.bodies for _, p in b.points]
    pts += [_world(motion, c.body, c.position) for c in mech.counterweights]
    pts += [_world(motion, x.carrier, x.position) for x in mech.counter_rotations]
    return pts


def _direction(v: complex) -> float:
    """Degrees of `v` (up for a null vector)."""
    if abs(v) < 1e-12:
        return 90.0
    return math.degrees(math.atan2(v.imag, v.real)) % 360


# Sizes of the drawn marks in page cm (the TikZ styles of derivation.tex.j2).
PIN_RADIUS = 0.05 + 0.02  # 1.4 pt and the line
LINK_HALF = 0.035  # 1.8 pt lines
ARM_HALF = 0.025
ARROW_RADIUS = 0.5
SLIDER_RADIUS = 0.52  # circumradius of the 9 mm x 5 mm box
GEAR_RADIUS = 0.22
COM_RADIUS = 0.17


def _pivot_box(at: complex) -> Box:
    return Box(at.real - 0.36, at.imag - 0.5, at.real + 0.36, at.imag)


def _arrow(
    at: complex, behind: float, ccw: bool, obstacles: Sequence[Obstacle]
) -> tuple[int, int, list[Obstacle]]:
    """The input arrow: a quarter arc of radius ARROW_RADIUS around the input joint,
    turned to the side where it crosses the fewest links, arms and counterweights (nearest
    the side behind the link on a tie). Returns start and end angles and its obstacles."""
    best: tuple[int, int, int] | None = None
    for k in range(12):
        step = 30 * ((k + 1) // 2) * (1 if k % 2 else -1)
        start = round(behind + step) % 360
        end = start + (90 if ccw else -90)
        pts = arc_points(at, ARROW_RADIUS, start, end)
        n = sum(
            1 for p in pts for o in obstacles if hits(Box(p.real, p.imag, p.real, p.imag), o, 0.06)
        )
        if best is None or n < best[0]:
            best = (n, start, end)
    assert best is not None
    _, start, end = best
    pts = arc_points(at, ARROW_RADIUS, start, end)
    marks: list[Obstacle] = [Circle(p, 0.06) for p in pts]
    marks.append(Circle(pts[-1], 0.12))  # the head
    lo, hi = (start, end) if end > start else (end, start)
    return (start, end, marks) if ccw else (hi, lo, marks)


def _sketch(
    mech: Mechanism,
    motion: Motion,
    disc_scale: float,
    paper: Callable[[complex], complex],
    frame: Box,
) -> _Sketch:
    """The TikZ drawing of `mech` at the first sample of `motion`; `paper` maps a world
    point (m) to the page (cm), so that every number TikZ reads stays small. Drawn in
    layers (links, sliders, pins, counterweights, gears, centre of mass, drivers), each
    adding the obstacles later labels and arrows avoid; then the labels are placed."""
    d = _Drawing(mech, motion, paper)
    d.links()
    d.sliders_and_guides()
    d.pins_and_pivots()
    d.counterweights(disc_scale)
    d.gears()
    com = d.centre_of_mass()
    d.input_arrows()
    placed = place(d.requests + d.body_requests + d.cw_requests, d.obstacles, frame)
    labels: list[dict[str, object]] = [{"at": _coord(p.box.centre), "text": p.text} for p in placed]
    leaders = [Tex(f"{_coord(p.leader()[0])} -- {_coord(p.leader()[1])}") for p in placed if p.far]
    return _Sketch(
        name=mech.name,
        bars=d.bars,
        plates=d.plates,
        arms=d.arms,
        pivots=d.pivots,
        guides=d.guides,
        sliders=d.sliders,
        pins=d.pins,
        discs=d.discs,
        gears=d.gear_marks,
        labels=labels,
        leaders=leaders,
        drivers=d.drivers,
        com=_coord(com),
        placed=placed,
        obstacles=d.obstacles,
    )


class _Drawing:
    """What `_sketch` draws, element kind by element kind, in page coordinates (cm)."""

    def __init__(self, mech: Mechanism, motion: Motion, paper: Callable[[complex], complex]):
        self.mech, self.motion, self.paper = mech, motion, paper
        self.bars: list[Tex] = []
        self.plates: list[Tex] = []
        self.sliders: list[dict[str, object]] = []
        self.guides: list[Tex] = []
        self.pins: list[Tex] = []
        self.pivots: list[Tex] = []
        self.arms: list[Tex] = []
        self.discs: list[dict[str, Tex]] = []
        self.gear_marks: list[dict[str, Tex]] = []
        self.drivers: list[dict[str, Tex]] = []
        self.obstacles: list[Obstacle] = []
        self.requests: list[Request] = []
        self.body_requests: list[Request] = []
        self.cw_requests: list[Request] = []
        self.drawn: set[str] = set()
        self.joint_at = {
            j.name: _world(motion, j.body_b, mech.body(j.body_b).point(j.point_b))
            for j in mech.joints
        }
        self.centre = sum(self.joint_at.values(), 0j) / max(len(self.joint_at), 1)

    def page(self, z: complex) -> Tex:
        return _coord(self.paper(z))

    def links(self) -> None:
        """Bars (two points) and plates (three or more) of the moving bodies but sliders,
        each with its label request beside it."""
        mech, motion, paper, page = self.mech, self.motion, self.paper, self.page
        slider_bodies = {j.body_b for j in mech.joints if j.kind == "prismatic"}
        drawn = {
            b.name: [_world(motion, b.name, p) for _, p in b.points]
            for b in mech.moving_bodies
            if b.name not in slider_bodies and len(b.points) > 1
        }
        self.drawn = set(drawn)
        mids = {name: sum(world, 0j) / len(world) for name, world in drawn.items()}
        for name, world in drawn.items():
            path = " -- ".join(page(z) for z in world)
            pz = [paper(z) for z in world]
            mid = mids[name]
            if len(world) > 2:
                self.plates.append(Tex(path + " -- cycle"))
                for p0, p1 in zip(pz, pz[1:] + pz[:1], strict=True):
                    self.obstacles.append(Segment(p0, p1, LINK_HALF))
                self.body_requests.append(Request(name, paper(mid), 0.0, 90.0))
                continue
            self.bars.append(Tex(path))
            self.obstacles.append(Segment(pz[0], pz[1], LINK_HALF))
            # beside the bar, on the side away from the nearest other bar (else the centre)
            others = [z for n, z in mids.items() if n != name]
            ref = (
                min(others, key=lambda z: (abs(z - mid), z.real, z.imag)) if others else self.centre
            )
            n = 1j * (world[1] - world[0])
            if ((mid - ref) * n.conjugate()).real < 0:
                n = -n
            along = tuple(
                paper(world[0] + t * (world[1] - world[0])) for t in (0.3, 0.7, 0.15, 0.85)
            )
            self.body_requests.append(
                Request(name, paper(mid), LINK_HALF, _direction(n), also=along)
            )

    def sliders_and_guides(self) -> None:
        mech, motion, paper, page = self.mech, self.motion, self.paper, self.page
        for j in mech.joints:
            if j.kind != "prismatic":
                continue
            slider = j.body_b
            at = _world(motion, slider, mech.body(slider).point(j.point_b))
            a = motion[j.body_a]
            angle = float(a.angle[0]) + j.axis_angle
            u = complex(math.cos(angle), math.sin(angle))
            g = _world(motion, j.body_a, mech.body(j.body_a).point(j.point_a))
            s = ((at - g) * u.conjugate()).real
            pad = 0.2 * max(abs(s), 0.05)  # the guide runs a little past its point and slider
            lo, hi = min(0.0, s) - pad, max(0.0, s) + pad
            self.guides.append(Tex(f"{page(g + lo * u)} -- {page(g + hi * u)}"))
            self.obstacles.append(Segment(paper(g + lo * u), paper(g + hi * u), ARM_HALF))
            rot = math.degrees(angle)
            self.sliders.append(
                {"at": page(at), "rotate": Tex(fmt(round(rot, 6), 6)), "end_on": False}
            )
            self.obstacles.append(Circle(paper(at), SLIDER_RADIUS))
            self.body_requests.append(Request(slider, paper(at), SLIDER_RADIUS * 0.6, 90.0))
            # the guide (the prismatic joint) named beside its middle, below it
            mid_guide = paper(g + (lo + hi) / 2 * u)
            self.requests.append(Request(j.name, mid_guide, ARM_HALF, 270.0))
            if j.body_a != GROUND and j.body_a not in self.drawn:
                # a moving body drawn as its guide alone (a leg's cylinder): named along it
                near_start = paper(g + (lo + 0.25 * (hi - lo)) * u)
                self.body_requests.append(
                    Request(j.body_a, near_start, ARM_HALF, _direction(1j * u))
                )

    def pins_and_pivots(self) -> None:
        for j in self.mech.joints:
            if j.kind != "revolute":
                continue
            at = self.joint_at[j.name]
            self.pins.append(self.page(at))
            self.obstacles.append(Circle(self.paper(at), PIN_RADIUS))
            if GROUND in (j.body_a, j.body_b):
                self.pivots.append(self.page(at))
                self.obstacles.append(_pivot_box(self.paper(at)))
                # above the pivot's triangle, on the outer side
                prefer = 135.0 if (at - self.centre).real < 0 else 45.0
            else:
                prefer = _direction(at - self.centre)
            self.requests.append(Request(j.name, self.paper(at), PIN_RADIUS, prefer))

    def counterweights(self, disc_scale: float) -> None:
        """Each counterweight a disc (area proportional to its mass) on an arm from the
        nearest point of its body."""
        mech, motion, paper, page = self.mech, self.motion, self.paper, self.page
        m_max = max((c.mass for c in mech.counterweights), default=1.0)
        for c in mech.counterweights:
            body = mech.body(c.body)
            at = _world(motion, c.body, c.position)
            anchors = [_world(motion, c.body, p) for _, p in body.points]
            near = min(anchors, key=lambda z: (abs(z - at), z.real, z.imag))
            self.arms.append(Tex(f"{page(near)} -- {page(at)}"))
            self.obstacles.append(Segment(paper(near), paper(at), ARM_HALF))
            r_mm = disc_scale * math.sqrt(c.mass / m_max)
            self.discs.append({"at": page(at), "radius": Tex(fmt(round(r_mm, 3), 4) + "mm")})
            self.obstacles.append(Circle(paper(at), r_mm / 10))
            self.cw_requests.append(Request(c.name, paper(at), r_mm / 10, _direction(at - near)))

    def gears(self) -> None:
        for x in self.mech.counter_rotations:
            at = _world(self.motion, x.carrier, x.position)
            self.gear_marks.append(
                {"at": self.page(at), "radius": Tex(f"{fmt(GEAR_RADIUS * 10, 4)}mm")}
            )
            self.obstacles.append(Circle(self.paper(at), GEAR_RADIUS))
            self.cw_requests.append(
                Request(x.name, self.paper(at), GEAR_RADIUS, _direction(at - self.centre))
            )

    def centre_of_mass(self) -> complex:
        """The whole mechanism's centre of mass (page), bodies and counterweights."""
        total = 0j
        mass = 0.0
        for b in self.mech.moving_bodies:
            total += b.mass * _world(self.motion, b.name, b.com)
            mass += b.mass
            for c in b.counterweights:
                total += c.mass * _world(self.motion, b.name, c.position)
                mass += c.mass
        com = self.paper(total / mass if mass > 0 else 0j)
        self.obstacles.append(Circle(com, COM_RADIUS))
        return com

    def input_arrows(self) -> None:
        """The arrow of each revolute input's sense of rotation, first tried behind the
        link, where it covers least."""
        for inp in self.mech.inputs:
            joint = self.mech.joint(inp.joint)
            if joint.kind != "revolute":
                continue
            behind = math.degrees(float(self.motion[inp.body].angle[0])) + 110
            at = self.paper(self.joint_at[joint.name])
            start, end, marks = _arrow(at, behind, inp.speed >= 0, self.obstacles)
            self.obstacles.extend(marks)
            self.drivers.append({"at": _coord(at), "start": Tex(str(start)), "end": Tex(str(end))})


def _schematic(original: Mechanism, balanced: Mechanism) -> dict[str, object]:
    mo, mb = initial_motion(original), initial_motion(balanced)
    pts = _sketch_points(original, mo) + _sketch_points(balanced, mb)
    xs = [z.real for z in pts]
    ys = [z.imag for z in pts]
    width = max(max(xs) - min(xs), 1e-3)
    height = max(max(ys) - min(ys), 1e-3)
    # both pictures at one scale, each fitting a half-width column (about 7 cm x 6 cm);
    # coordinates are written in cm on the page, from the lower left corner of the drawing
    cm_per_m = float(f"{min(5.8 / width, 5.2 / height):.4g}")
    corner = complex(min(xs), min(ys))

    def paper(z: complex) -> complex:
        return (z - corner) * cm_per_m

    margin = 1.05  # cm around the drawing, for pivots, discs and labels
    lo = complex(-margin, -margin)
    hi = paper(complex(max(xs), max(ys))) + complex(margin, margin)
    frame = Box(lo.real, lo.imag, hi.real, hi.imag)
    return {
        "unit": Tex("1cm"),
        "box": Tex(f"{_coord(lo)} rectangle {_coord(hi)}"),
        "original": _sketch(original, mo, 3.0, paper, frame),
        "balanced": _sketch(balanced, mb, 3.0, paper, frame),
    }


# ---- the plots ------------------------------------------------------------------------
