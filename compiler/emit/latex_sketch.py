"""The mechanism sketch of derivation.tex: a TikZ drawing of the original and the balanced
design at the initial configuration (links, pins, guides, counterweights, labels, the
input arrow, the centre of mass), in page centimetres."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from compiler.emit.escape import fmt
from compiler.emit.tex import Tex
from compiler.ir.mechanism import GROUND, Mechanism
from compiler.kinematics import Motion, drive, solve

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
    sliders: list[dict[str, Tex]]  # at, rotate
    pins: list[Tex]  # revolute joint positions
    discs: list[dict[str, Tex]]  # counterweights: at, radius
    labels: list[dict[str, object]]  # at, options (TikZ node options), text
    driver: dict[str, Tex]  # the input joint: at, start, end (arrow arc, degrees)
    com: Tex  # the whole mechanism's centre of mass


def _world(motion: Motion, body: str, p: tuple[float, float]) -> complex:
    pos, _, _ = motion[body].point(complex(p[0], p[1]))
    return complex(pos[0])


def _sketch_points(mech: Mechanism, motion: Motion) -> list[complex]:
    pts = [_world(motion, b.name, p) for b in mech.bodies for _, p in b.points]
    pts += [_world(motion, c.body, c.position) for c in mech.counterweights]
    return pts


def _anchor_away(direction: complex) -> Tex:
    """Node options placing a label on the `direction` side of its point."""
    if abs(direction) < 1e-12:
        direction = 1j
    deg = round(math.degrees(math.atan2(-direction.imag, -direction.real)))
    return Tex(f"anchor={deg % 360}")


def _sketch(
    mech: Mechanism, motion: Motion, disc_scale: float, paper: Callable[[complex], complex]
) -> _Sketch:
    """The TikZ drawing of `mech` at the first sample of `motion`; `paper` maps a world
    point (m) to the page (cm), so that every number TikZ reads stays small."""

    def page(z: complex) -> Tex:
        return _coord(paper(z))

    bars: list[Tex] = []
    plates: list[Tex] = []
    labels: list[dict[str, object]] = []
    sliders: list[dict[str, Tex]] = []
    guides: list[Tex] = []
    slider_bodies = {j.body_b for j in mech.joints if j.kind == "prismatic"}
    joint_at = {
        j.name: _world(motion, j.body_b, mech.body(j.body_b).point(j.point_b)) for j in mech.joints
    }
    centre = sum(joint_at.values(), 0j) / max(len(joint_at), 1)
    drawn = {
        b.name: [_world(motion, b.name, p) for _, p in b.points]
        for b in mech.moving_bodies
        if b.name not in slider_bodies and len(b.points) > 1
    }
    mids = {name: sum(world, 0j) / len(world) for name, world in drawn.items()}
    for name, world in drawn.items():
        path = " -- ".join(page(z) for z in world)
        mid = mids[name]
        if len(world) > 2:
            plates.append(Tex(path + " -- cycle"))
            labels.append({"at": page(mid), "options": Tex("anchor=center"), "text": name})
            continue
        bars.append(Tex(path))
        # beside the bar, on the side away from the nearest other bar (else from the centre)
        others = [z for n, z in mids.items() if n != name]
        ref = min(others, key=lambda z: (abs(z - mid), z.real, z.imag)) if others else centre
        n = 1j * (world[1] - world[0])
        if ((mid - ref) * n.conjugate()).real < 0:
            n = -n
        labels.append({"at": page(mid), "options": _anchor_away(n), "text": name})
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
        pad = 0.2 * max(abs(s), 0.05)  # the guide runs a little past its point and the slider
        lo, hi = min(0.0, s) - pad, max(0.0, s) + pad
        guides.append(Tex(f"{page(g + lo * u)} -- {page(g + hi * u)}"))
        rot = math.degrees(angle)
        sliders.append({"at": page(at), "rotate": Tex(fmt(round(rot, 6), 6))})
        labels.append({"at": page(at), "options": Tex("anchor=north, yshift=-3mm"), "text": slider})
    pins = []
    pivots = []
    for j in mech.joints:
        if j.kind != "revolute":
            continue
        at = joint_at[j.name]
        pins.append(page(at))
        if GROUND in (j.body_a, j.body_b):
            pivots.append(page(at))
            # above the pivot's triangle, on the outer side
            side = "south east" if (at - centre).real < 0 else "south west"
            opts = Tex(f"anchor={side}")
        else:
            opts = _anchor_away(at - centre)
        labels.append({"at": page(at), "options": opts, "text": j.name})
    arms = []
    discs = []
    m_max = max((c.mass for c in mech.counterweights), default=1.0)
    for c in mech.counterweights:
        body = mech.body(c.body)
        at = _world(motion, c.body, c.position)
        anchors = [_world(motion, c.body, p) for _, p in body.points]
        near = min(anchors, key=lambda z: (abs(z - at), z.real, z.imag))
        arms.append(Tex(f"{page(near)} -- {page(at)}"))
        # disc area proportional to mass
        r_mm = disc_scale * math.sqrt(c.mass / m_max)
        discs.append({"at": page(at), "radius": Tex(fmt(round(r_mm, 3), 4) + "mm")})
    total = 0j
    mass = 0.0
    for b in mech.moving_bodies:
        total += b.mass * _world(motion, b.name, b.com)
        mass += b.mass
        for c in b.counterweights:
            total += c.mass * _world(motion, b.name, c.position)
            mass += c.mass
    first = mech.inputs[0]
    inp = mech.joint(first.joint)
    # the arrow of the (first) input's sense of rotation, on the side of the pivot behind
    # the link
    behind = round(math.degrees(float(motion[first.body].angle[0]))) + 110
    turn = 90 if first.speed >= 0 else -90
    start, end = (behind, behind + turn) if turn > 0 else (behind - turn, behind)
    driver = {
        "at": page(joint_at[inp.name]),
        "start": Tex(str(start)),
        "end": Tex(str(end)),
    }
    return _Sketch(
        name=mech.name,
        bars=bars,
        plates=plates,
        arms=arms,
        pivots=pivots,
        guides=guides,
        sliders=sliders,
        pins=pins,
        discs=discs,
        labels=labels,
        driver=driver,
        com=page(total / mass if mass > 0 else 0j),
    )


def _schematic(original: Mechanism, balanced: Mechanism) -> dict[str, object]:
    mo = solve(original, drive.initial(original))
    mb = solve(balanced, drive.initial(balanced))
    pts = _sketch_points(original, mo) + _sketch_points(balanced, mb)
    xs = [z.real for z in pts]
    ys = [z.imag for z in pts]
    width = max(max(xs) - min(xs), 1e-3)
    height = max(max(ys) - min(ys), 1e-3)
    # both pictures at one scale, each fitting a half-width column (about 7 cm x 6 cm);
    # coordinates are written in cm on the page, from the lower left corner of the drawing
    cm_per_m = float(f"{min(6.5 / width, 5.5 / height):.4g}")
    corner = complex(min(xs), min(ys))

    def paper(z: complex) -> complex:
        return (z - corner) * cm_per_m

    margin = 0.7  # cm around the drawing, for pivots, discs and labels
    lo = complex(-margin, -margin)
    hi = paper(complex(max(xs), max(ys))) + complex(margin, margin)
    return {
        "unit": Tex("1cm"),
        "box": Tex(f"{_coord(lo)} rectangle {_coord(hi)}"),
        "original": _sketch(original, mo, 3.0, paper),
        "balanced": _sketch(balanced, mb, 3.0, paper),
    }


# ---- the plots ------------------------------------------------------------------------
