"""Label placement for the mechanism sketch: every label's box is estimated from its
character count at the sketch's font size, and placed at the first of a fixed list of
candidate positions around its anchor that overlaps no other label, joint marker, link,
arm, counterweight, slider, pivot or input arrow (all in page centimetres). Deterministic:
the candidates and the order in which labels are placed are fixed."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

# \scriptsize of an 11 pt article is 8 pt. Glyph widths of Computer Modern Roman at 8 pt,
# rounded up (cm): lower case about 0.5 em, m and w 0.8 em, capitals and the escaped
# underscore wider; the node's inner sep of 1.5 pt each side comes on top. The estimate
# errs on the large side, so a real label fits inside its estimated box.
CHAR_WIDTH = 0.15  # a glyph not in the classes below
_WIDE, _CAPITAL, _DIGIT, _NARROW = 0.24, 0.21, 0.15, 0.14
LABEL_HEIGHT = 0.36
INNER_SEP = 0.053
GAP = 0.04  # clearance kept between a label and anything else


@dataclass(frozen=True)
class Box:
    x0: float
    y0: float
    x1: float
    y1: float

    def grown(self, d: float) -> Box:
        return Box(self.x0 - d, self.y0 - d, self.x1 + d, self.y1 + d)

    def overlaps(self, other: Box) -> bool:
        return not (
            self.x1 <= other.x0 or other.x1 <= self.x0 or self.y1 <= other.y0 or other.y1 <= self.y0
        )

    @property
    def centre(self) -> complex:
        return complex((self.x0 + self.x1) / 2, (self.y0 + self.y1) / 2)

    def distance(self, p: complex) -> float:
        dx = max(self.x0 - p.real, 0.0, p.real - self.x1)
        dy = max(self.y0 - p.imag, 0.0, p.imag - self.y1)
        return math.hypot(dx, dy)

    def corners(self) -> tuple[complex, ...]:
        return (
            complex(self.x0, self.y0),
            complex(self.x1, self.y0),
            complex(self.x1, self.y1),
            complex(self.x0, self.y1),
        )


@dataclass(frozen=True)
class Circle:
    centre: complex
    radius: float


@dataclass(frozen=True)
class Segment:
    a: complex
    b: complex
    half_width: float


Obstacle = Box | Circle | Segment


def label_size(text: str) -> tuple[float, float]:
    """Estimated width and height (cm) of a sketch label."""
    width = 0.0
    for ch in text:
        if ch in "mwMW_":
            width += _WIDE
        elif ch.isupper():
            width += _CAPITAL
        elif ch.isdigit():
            width += _DIGIT
        elif ch.islower():
            width += _NARROW
        else:
            width += CHAR_WIDTH
    return width + 2 * INNER_SEP, LABEL_HEIGHT


def _point_segment(p: complex, a: complex, b: complex) -> float:
    d = b - a
    if abs(d) < 1e-12:
        return abs(p - a)
    t = min(1.0, max(0.0, ((p - a) * d.conjugate()).real / abs(d) ** 2))
    return abs(p - (a + t * d))


def _segments_cross(a: complex, b: complex, c: complex, d: complex) -> bool:
    def cross(u: complex, v: complex) -> float:
        return (u.conjugate() * v).imag

    d1, d2 = cross(b - a, c - a), cross(b - a, d - a)
    d3, d4 = cross(d - c, a - c), cross(d - c, b - c)
    return d1 * d2 < 0 and d3 * d4 < 0


def box_segment_distance(box: Box, a: complex, b: complex) -> float:
    if box.distance(a) == 0.0 or box.distance(b) == 0.0:
        return 0.0
    cs = box.corners()
    for i in range(4):
        if _segments_cross(a, b, cs[i], cs[(i + 1) % 4]):
            return 0.0
    return min(
        min(box.distance(a), box.distance(b)),
        min(_point_segment(c, a, b) for c in cs),
    )


def hits(box: Box, obstacle: Obstacle, gap: float = GAP) -> bool:
    """Whether `box` comes closer than `gap` to `obstacle`."""
    if isinstance(obstacle, Box):
        return box.grown(gap).overlaps(obstacle)
    if isinstance(obstacle, Circle):
        return box.distance(obstacle.centre) < obstacle.radius + gap
    return _near_segment(box, obstacle.a, obstacle.b, obstacle.half_width + gap)


def _near_segment(box: Box, a: complex, b: complex, d: float) -> bool:
    """box_segment_distance(box, a, b) < d, the exact distance only when the box comes
    within d of the segment's bounding box."""
    if (
        box.x1 + d < min(a.real, b.real)
        or box.x0 - d > max(a.real, b.real)
        or box.y1 + d < min(a.imag, b.imag)
        or box.y0 - d > max(a.imag, b.imag)
    ):
        return False
    return box_segment_distance(box, a, b) < d


# Candidate directions, in degrees, tried in order of their distance from the preferred one.
_DIRECTIONS = tuple(range(0, 360, 15))
_OFFSETS = (0.0, 0.15, 0.35, 0.6, 0.9, 1.3, 1.8)


def _box_at(anchor: complex, direction: float, distance: float, w: float, h: float) -> Box:
    """The box whose side (or corner) towards `anchor` is `distance` from it in `direction`."""
    u = complex(math.cos(math.radians(direction)), math.sin(math.radians(direction)))
    s = max(abs(u.real), abs(u.imag))
    c = anchor + distance * u + complex(u.real / s * w / 2, u.imag / s * h / 2)
    return Box(c.real - w / 2, c.imag - h / 2, c.real + w / 2, c.imag + h / 2)


@dataclass(frozen=True)
class Request:
    """A label to place: its text, its anchor, the clearance around the anchor (the
    marker's radius), the preferred direction (degrees) and the obstacles it may touch
    (its own link, which it names: nothing)."""

    text: str
    anchor: complex
    clearance: float
    prefer: float
    own: tuple[Obstacle, ...] = ()
    # further points the label may stand beside, tried after `anchor` at each offset (along
    # a bar: the label may slide along the bar it names)
    also: tuple[complex, ...] = ()


@dataclass(frozen=True)
class Placed:
    text: str
    box: Box
    clean: bool  # placed without touching anything
    anchor: complex = 0j
    far: bool = False  # placed away from its anchor: drawn with a leader line

    def leader(self) -> tuple[complex, complex]:
        """From the anchor to the nearest point of the box."""
        b = self.box
        near = complex(
            min(max(self.anchor.real, b.x0), b.x1), min(max(self.anchor.imag, b.y0), b.y1)
        )
        return self.anchor, near


FAR = 0.5  # cm: a label placed this far beyond its anchor's clearance gets a leader line


def place(
    requests: Sequence[Request],
    obstacles: Sequence[Obstacle],
    frame: Box,
    offsets: Sequence[float] = _OFFSETS,
) -> list[Placed]:
    """Each request's box, in order: the first candidate (nearest the preferred
    direction, then the smallest offset of `offsets`) inside `frame` that hits no obstacle
    and no label placed before it; failing that, the candidate with the fewest hits."""
    placed: list[Placed] = []
    leaders: list[Segment] = []
    extents = [_extent(o) for o in obstacles]
    for r in requests:
        w, h = label_size(r.text)
        # only the obstacles a candidate box can come near (every candidate lies within
        # `reach` of its anchor): the same result, fewer tests
        reach = r.clearance + 2 * GAP + max(offsets) + w + h + GAP
        near = [
            o
            for o, e in zip(obstacles, extents, strict=True)
            if o not in r.own and any(e.distance(a) <= reach for a in (r.anchor, *r.also))
        ]
        order = sorted(
            _DIRECTIONS, key=lambda d: (min(abs(d - r.prefer) % 360, -abs(d - r.prefer) % 360), d)
        )
        best: tuple[int, Box] | None = None
        chosen: Box | None = None
        candidates = (
            (anchor, d, off)
            for off in offsets
            for anchor in (r.anchor, *r.also)
            for d in order
            if anchor == r.anchor or abs(d - r.prefer) % 360 in (0, 180)
        )
        where: dict[Box, tuple[complex, float]] = {}
        for anchor, d, off in candidates:
            box = _box_at(anchor, d, r.clearance + 2 * GAP + off, w, h)
            where[box] = (anchor, off)
            count = 0 if frame_contains(frame, box) else 1
            count += sum(1 for o in near if hits(box, o))
            count += sum(1 for p in placed if hits(box, p.box))
            count += sum(1 for ln in leaders if hits(box, ln))
            if off >= FAR:  # its leader line must cross no label placed before it
                a, b = Placed(r.text, box, True, r.anchor).leader()
                count += sum(1 for p in placed if _near_segment(p.box, a, b, GAP))
            if count == 0:
                chosen = box
                break
            if best is None or count < best[0]:
                best = (count, box)
        clean = chosen is not None
        if chosen is None:
            assert best is not None
            chosen = best[1]
        anchor, off = where[chosen]
        placed.append(Placed(r.text, chosen, clean, r.anchor, off >= FAR))
        if off >= FAR:
            leaders.append(Segment(*placed[-1].leader(), 0.01))
    return placed


def _extent(o: Obstacle) -> Box:
    """The axis-aligned box around an obstacle."""
    if isinstance(o, Box):
        return o
    if isinstance(o, Circle):
        c = o.centre
        return Box(c.real, c.imag, c.real, c.imag).grown(o.radius)
    lo = complex(min(o.a.real, o.b.real), min(o.a.imag, o.b.imag))
    hi = complex(max(o.a.real, o.b.real), max(o.a.imag, o.b.imag))
    return Box(lo.real, lo.imag, hi.real, hi.imag).grown(o.half_width)


def frame_contains(frame: Box, box: Box) -> bool:
    return frame.x0 <= box.x0 and box.x1 <= frame.x1 and frame.y0 <= box.y0 and box.y1 <= frame.y1


def arc_points(centre: complex, radius: float, start: float, end: float) -> list[complex]:
    """Points along an arc (degrees), for an arrow drawn as an obstacle."""
    n = 7
    return [
        centre
        + radius
        * complex(
            math.cos(math.radians(start + (end - start) * i / (n - 1))),
            math.sin(math.radians(start + (end - start) * i / (n - 1))),
        )
        for i in range(n)
    ]
