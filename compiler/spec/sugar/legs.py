"""`mechanism.legs`: a leg written once and repeated about an axis (docs/spec.md, "Legs").

    legs:
      repeat: {count: 3, about: [0, 0], angles: [-90 deg, 30 deg, 150 deg]}  # or step:
      points: {ground: {A: [350 mm, 0]}, platform: {C: [100 mm, 0]}}          # leg frame
      bodies: {cylinder: {...}, rod: {...}}                                   # own frames
      joints: {A: {type: revolute, connects: [ground.A, cylinder.A]}, ...}
      assembly: {...}
      overrides: {2: {rod: {mass: 0.4 kg}}}

Leg i (1-based) gets the bodies `cylinder<i>`, `rod<i>` (copies: a body's points and
centre of mass are in its own frame, which the compiler places from the joints), the
joints `A<i>`, ..., and on each non-leg body named under `points` the points `A<i>`,
rotated about `about` by the leg's angle (prismatic axes on a non-leg guide body turn
with them). References in `connects` and `assembly` follow the renaming; a reference to a
non-leg body's point that is not a template point is kept (a point every leg shares).
Generated bodies, joints and points follow the spec's own, leg by leg, in template order.
"""

from __future__ import annotations

import copy
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any, Final, NamedTuple

from compiler.errors import Diagnostic, SpecError, diagnostic, locate, warn
from compiler.spec.model_base import IDENTIFIER_PATTERN
from compiler.spec.units import BareNumber, Dimension, QuantityError, parse_quantity, show
from compiler.spec.yaml_source import _join

GROUND: Final = "ground"
AT: Final = "mechanism.legs"
MAX_LEGS: Final = 64
_KEYS: Final = ("repeat", "points", "bodies", "joints", "assembly", "overrides")
_REPEAT_KEYS: Final = ("count", "angles", "step", "start", "about")
_IDENT: Final = re.compile(IDENTIFIER_PATTERN)


class Origin(NamedTuple):
    """Where a generated field comes from: a path in the user's file, and the leg."""

    path: str
    leg: int


@dataclass
class Expansion:
    data: Any  # the tree written out in full
    smap: dict[str, tuple[int, int]]  # the user's source map plus every generated path
    origins: dict[str, Origin] = field(default_factory=dict)  # generated path -> source
    legs: int = 0  # legs generated (0: the spec has no `legs`)


def relabel(diags: list[Diagnostic], origins: Mapping[str, tuple[str, int]]) -> list[Diagnostic]:
    """Diagnostics of generated fields reworded at their template field, naming the leg."""
    if not origins:
        return diags
    out = []
    for d in diags:
        p = d.field
        while p and p not in origins:
            p = p.rpartition(".")[0]
        if not p:
            out.append(d)
            continue
        src, leg = origins[p]
        out.append(replace(d, field=src + d.field[len(p) :], message=f"leg {leg}: {d.message}"))
    return out


def expand(data: Any, smap: dict[str, tuple[int, int]], file: str) -> Expansion:
    """The spec tree with `mechanism.legs` written out (SpecError, located in the
    template, on a malformed shorthand); a tree without it unchanged."""
    mech = data.get("mechanism") if isinstance(data, dict) else None
    if not (isinstance(mech, dict) and mech.get("kind") == "planar-linkage" and "legs" in mech):
        return Expansion(data, dict(smap))
    x = _Expander(file, dict(smap))
    out = x.run(data)
    if x.diags:
        raise SpecError(sorted(x.diags, key=lambda d: (d.line, d.column)))
    for dst, o in x.origins.items():
        x.smap[dst] = locate(x.smap, o.path)
    return Expansion(out, x.smap, x.origins, x.count)


def _cos_sin(a: float) -> tuple[float, float]:
    """cos, sin; exact at multiples of 30 and 45 deg (sin 30 deg = 0.5, cos 90 deg = 0),
    so that a point on an axis stays on it."""
    d = math.degrees(a)
    for unit in (30, 45):
        k = d / unit
        if abs(k - round(k)) < 1e-9:
            quadrant, rest = divmod(round(k) * unit % 360, 90)
            c, s = _FIRST_QUADRANT[rest]
            for _ in range(quadrant):
                c, s = -s, c  # a quarter turn further
            return c, s
    return math.cos(a), math.sin(a)


_R3, _R2 = math.sqrt(3) / 2, math.sqrt(0.5)
_FIRST_QUADRANT: Final = {0: (1.0, 0.0), 30: (_R3, 0.5), 45: (_R2, _R2), 60: (0.5, _R3)}


def _metres(v: float) -> str:
    return f"{v + 0.0!r} m"


class _Expander:
    def __init__(self, file: str, smap: dict[str, tuple[int, int]]):
        self.file = file
        self.smap = smap
        self.diags: list[Diagnostic] = []
        self.origins: dict[str, Origin] = {}
        self.count = 0

    def err(self, at: str, message: str) -> None:
        self.diags.append(diagnostic(self.file, self.smap, at, message))

    def quantity(self, value: Any, dim: Dimension, at: str) -> float | None:
        try:
            return parse_quantity(value, dim)
        except BareNumber as e:
            warn(diagnostic(self.file, self.smap, at, str(e)))
            return float(value)
        except QuantityError as e:
            self.err(at, str(e))
            return None

    def point(self, value: Any, at: str) -> tuple[float, float] | None:
        if not isinstance(value, list) or len(value) != 2:
            self.err(at, f"expected a point [x, y], got {show(value)}")
            return None
        x, y = (self.quantity(v, "length", f"{at}.{k}") for k, v in enumerate(value))
        return None if x is None or y is None else (x, y)

    def mapping(self, value: Any, at: str, what: str) -> dict[str, Any]:
        if value is None:
            return {}
        if not isinstance(value, dict):
            self.err(at, f"expected a mapping of {what}, got {show(value)}")
            return {}
        return value

    def keys(self, value: dict[str, Any], at: str, allowed: tuple[str, ...]) -> None:
        for k in value:
            if k not in allowed:
                self.err(
                    _join(at, k), f"unknown key {show(k)} (expected one of: {', '.join(allowed)})"
                )

    def record(self, value: Any, dst: str, src: str, leg: int) -> None:
        """Every path of `value` copied from `src` to `dst` (for locations and relabel)."""
        for k in [p for p in self.origins if p == dst or p.startswith(dst + ".")]:
            del self.origins[k]
        self.origins[dst] = Origin(src, leg)
        if isinstance(value, dict):
            for k, v in value.items():
                self.record(v, _join(dst, k), _join(src, k), leg)
        elif isinstance(value, list):
            for n, v in enumerate(value):
                self.record(v, _join(dst, n), _join(src, n), leg)

    # ---- the template ---------------------------------------------------------------------
    def angles(self, rep: Any) -> list[float]:
        at = f"{AT}.repeat"
        if not isinstance(rep, dict):
            self.err(
                at, f"expected a mapping {{count, angles}} or {{count, step}}, got {show(rep)}"
            )
            return []
        self.keys(rep, at, _REPEAT_KEYS)
        count = rep.get("count")
        if count is not None and (
            isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= MAX_LEGS
        ):
            self.err(
                f"{at}.count",
                f"expected a whole number of legs, 1 to {MAX_LEGS}, got {show(count)}",
            )
            return []
        if ("angles" in rep) == ("step" in rep):
            self.err(at, "give exactly one of angles (one per leg) or step (with count)")
            return []
        if "angles" in rep:
            given = rep["angles"]
            if not isinstance(given, list) or not 1 <= len(given) <= MAX_LEGS:
                self.err(
                    f"{at}.angles", f"expected a list of 1 to {MAX_LEGS} angles, got {show(given)}"
                )
                return []
            if count is not None and count != len(given):
                self.err(f"{at}.angles", f"{len(given)} angles for count {count}: give one per leg")
            if "start" in rep:
                self.err(f"{at}.start", "start goes with step, not with angles")
            out = [self.quantity(v, "angle", f"{at}.angles.{k}") for k, v in enumerate(given)]
            return [a for a in out if a is not None] if None not in out else []
        if count is None:
            self.err(at, "step needs count (the number of legs)")
            return []
        step = self.quantity(rep["step"], "angle", f"{at}.step")
        start = self.quantity(rep.get("start", 0), "angle", f"{at}.start")
        if step is None or start is None:
            return []
        return [start + k * step for k in range(count)]

    def centres(self, about: Any, bodies: list[str]) -> dict[str, tuple[float, float]]:
        at = f"{AT}.repeat.about"
        if isinstance(about, dict):
            out = {}
            for b, p in about.items():
                if b not in bodies:
                    self.err(
                        _join(at, b),
                        f"{show(b)} has no points in the legs "
                        f"(bodies under points: {', '.join(bodies) or 'none'})",
                    )
                c = self.point(p, _join(at, b))
                if c is not None:
                    out[b] = c
            return {b: out.get(b, (0.0, 0.0)) for b in bodies}
        c = (0.0, 0.0) if about is None else self.point(about, at)
        return {b: c or (0.0, 0.0) for b in bodies}

    def run(self, data: dict[str, Any]) -> dict[str, Any]:
        data = dict(data)
        mech = {k: v for k, v in data["mechanism"].items() if k != "legs"}
        legs = data["mechanism"]["legs"]
        if not isinstance(legs, dict):
            self.err(
                AT, f"expected a mapping (repeat, points, bodies, joints, ...), got {show(legs)}"
            )
            return data
        self.keys(legs, AT, _KEYS)
        if "repeat" not in legs:
            self.err(AT, "missing key repeat (count and angles or step)")
        angles = self.angles(legs.get("repeat"))
        self.count = len(angles)
        t = _Template(self, legs, mech)
        if self.diags or not angles:
            return data
        rep = legs["repeat"]
        centres = self.centres(rep.get("about"), list(t.points))
        overrides = t.overrides(legs.get("overrides"), len(angles))
        if self.diags:
            return data
        bodies, joints = dict(t.bodies_in), dict(t.joints_in)
        assembly = dict(
            self.mapping(mech.get("assembly"), "mechanism.assembly", "assembly choices")
        )
        for i, theta in enumerate(angles, start=1):
            t.leg(i, theta, centres, overrides.get(i, {}), bodies, joints, assembly)
        written = {
            "bodies": bodies,
            "joints": joints,
            **({"assembly": assembly} if assembly else {}),
        }
        order = list(data["mechanism"])  # the sections the legs add take the place of `legs`
        at = order.index("legs")
        order[at:at] = [k for k in written if k not in order]
        data["mechanism"] = {k: written.get(k, mech.get(k)) for k in order if k != "legs"}
        return data


class _Template:
    """The leg template, checked; `leg` writes out one leg."""

    def __init__(self, x: _Expander, legs: dict[str, Any], mech: dict[str, Any]):
        self.x = x
        self.bodies_in = x.mapping(mech.get("bodies"), "mechanism.bodies", "bodies")
        self.joints_in = x.mapping(mech.get("joints"), "mechanism.joints", "joints")
        self.bodies = x.mapping(legs.get("bodies"), f"{AT}.bodies", "leg bodies")
        self.joints = x.mapping(legs.get("joints"), f"{AT}.joints", "leg joints")
        self.assembly = x.mapping(legs.get("assembly"), f"{AT}.assembly", "assembly choices")
        self.points: dict[str, dict[str, tuple[float, float]]] = {}
        if not self.bodies and not self.joints:
            x.err(AT, "a leg needs bodies or joints")
        for section, names in (("bodies", self.bodies), ("joints", self.joints)):
            for name in names:
                if not _IDENT.fullmatch(name):
                    x.err(
                        _join(f"{AT}.{section}", name),
                        f"must be an ASCII identifier, got {show(name)}",
                    )
        for name in self.bodies:
            if name == GROUND or name in self.bodies_in:
                x.err(
                    f"{AT}.bodies.{name}",
                    f"{show(name)} is a body of the spec: a leg body needs its own name",
                )
        pts = x.mapping(legs.get("points"), f"{AT}.points", "points by body")
        for b, ps in pts.items():
            at = _join(f"{AT}.points", b)
            if b in self.bodies:
                x.err(
                    at, f"{b} is a leg body: give its points in bodies.{b}.points (its own frame)"
                )
            elif b not in self.bodies_in:
                x.err(at, f"unknown body {show(b)} (bodies: {', '.join(self.bodies_in) or 'none'})")
            got = {p: x.point(v, _join(at, p)) for p, v in x.mapping(ps, at, "points").items()}
            self.points[b] = {p: v for p, v in got.items() if v is not None}

    def overrides(self, value: Any, n: int) -> dict[int, dict[str, Any]]:
        x, at = self.x, f"{AT}.overrides"
        out: dict[int, dict[str, Any]] = {}
        for key, over in x.mapping(value, at, "legs (1, 2, ...)").items():
            here = _join(at, key)
            if not (key.isascii() and key.isdigit() and 1 <= int(key) <= n):
                x.err(here, f"expected a leg number 1 to {n}, got {show(key)}")
                continue
            over = x.mapping(over, here, "leg bodies, points or joints")
            allowed = (*self.bodies, "points", "joints")
            x.keys(over, here, allowed)
            for name in x.mapping(over.get("joints"), _join(here, "joints"), "joints"):
                if name not in self.joints:
                    x.err(_join(_join(here, "joints"), name), f"the leg has no joint {show(name)}")
            for b, ps in x.mapping(over.get("points"), _join(here, "points"), "points").items():
                at = _join(_join(here, "points"), b)
                for p in x.mapping(ps, at, "points"):
                    if p not in self.points.get(b, {}):
                        x.err(_join(at, p), f"the legs have no point {show(p)} on {show(b)}")
            out[int(key)] = over
        return out

    def ref(self, ref: Any, i: int) -> Any:
        if not isinstance(ref, str) or ref.count(".") != 1:
            return ref
        b, p = ref.split(".")
        if b in self.bodies:
            return f"{b}{i}.{p}"
        if p in self.points.get(b, {}):
            return f"{b}.{p}{i}"
        return ref

    def leg(
        self,
        i: int,
        theta: float,
        centres: dict[str, tuple[float, float]],
        over: dict[str, Any],
        bodies: dict[str, Any],
        joints: dict[str, Any],
        assembly: dict[str, Any],
    ) -> None:
        x = self.x
        for name, spec in self.bodies.items():
            new, dst = f"{name}{i}", f"mechanism.bodies.{name}{i}"
            if new in bodies:
                x.err(f"{AT}.bodies.{name}", f"leg {i}: body {new} is already in the spec")
                continue
            bodies[new] = copy.deepcopy(spec)
            x.record(spec, dst, f"{AT}.bodies.{name}", i)
            if name in over:
                self.merge(bodies[new], over[name], dst, _join(_over(i), name), i)
        c, s = _cos_sin(theta)
        moved = x.mapping(over.get("points"), "", "points")
        for b, ps in self.points.items():
            body = bodies[b] = copy.deepcopy(bodies[b]) if isinstance(bodies[b], dict) else {}
            points = body["points"] = dict(
                x.mapping(body.get("points"), f"mechanism.bodies.{b}.points", "points")
            )
            cx, cy = centres[b]
            for p, (px, py) in ps.items():
                src = f"{AT}.points.{b}.{p}"
                if p in x.mapping(moved.get(b), "", "points"):
                    src = _join(_join(_join(_over(i), "points"), b), p)
                    got = x.point(moved[b][p], src)
                    if got is None:
                        continue
                    px, py = got
                new = f"{p}{i}"
                if new in points:
                    x.err(src, f"leg {i}: body {b} already has a point {new}")
                    continue
                dx, dy = px - cx, py - cy
                points[new] = [_metres(cx + c * dx - s * dy), _metres(cy + s * dx + c * dy)]
                x.record(points[new], f"mechanism.bodies.{b}.points.{new}", src, i)
        self.leg_joints(i, theta, over, joints, assembly)

    def leg_joints(
        self,
        i: int,
        theta: float,
        over: dict[str, Any],
        joints: dict[str, Any],
        assembly: dict[str, Any],
    ) -> None:
        x = self.x
        jover = x.mapping(over.get("joints"), "", "joints")
        for name, spec in self.joints.items():
            new, dst = f"{name}{i}", f"mechanism.joints.{name}{i}"
            if new in joints:
                x.err(f"{AT}.joints.{name}", f"leg {i}: joint {new} is already in the spec")
                continue
            j = joints[new] = copy.deepcopy(spec)
            x.record(spec, dst, f"{AT}.joints.{name}", i)
            if name in jover:
                self.merge(j, jover[name], dst, _join(_join(_over(i), "joints"), name), i)
            if not isinstance(j, dict):
                continue
            ends = j.get("connects")
            if isinstance(ends, list):
                j["connects"] = [self.ref(r, i) for r in ends]
                guide = ends[0].partition(".")[0] if ends and isinstance(ends[0], str) else None
                if j.get("type") == "prismatic" and guide not in self.bodies and "axis" in j:
                    axis = x.quantity(j["axis"], "angle", f"{dst}.axis")
                    if axis is not None:
                        j["axis"] = f"{axis + theta + 0.0!r} rad"
        for name, spec in self.assembly.items():
            new = f"{name}{i}" if name in self.joints else name
            if new in assembly:
                x.err(
                    f"{AT}.assembly.{name}",
                    f"leg {i}: an assembly choice for {new} is already given",
                )
                continue
            a = assembly[new] = copy.deepcopy(spec)
            x.record(spec, f"mechanism.assembly.{new}", f"{AT}.assembly.{name}", i)
            if isinstance(a, dict) and isinstance(a.get("left_of"), list):
                a["left_of"] = [
                    f"{j}{i}" if isinstance(j, str) and j in self.joints else j
                    for j in a["left_of"]
                ]

    def merge(self, base: Any, over: Any, dst: str, src: str, i: int) -> None:
        """`over` merged into `base` (mappings key by key, anything else replaced)."""
        if not isinstance(base, dict) or not isinstance(over, dict):
            return
        for k, v in over.items():
            if isinstance(v, dict) and isinstance(base.get(k), dict):
                self.merge(base[k], v, _join(dst, k), _join(src, k), i)
            else:
                base[k] = copy.deepcopy(v)
                self.x.record(v, _join(dst, k), _join(src, k), i)


def _over(i: int) -> str:
    """The path of leg i's overrides (the key is quoted: `overrides."2"`)."""
    return _join(f"{AT}.overrides", str(i))
