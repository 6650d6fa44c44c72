"""Spec format of planar parallel robots with prismatic legs (3-RPR), and its loader.

A robot spec has `robot:` instead of `mechanism:` (docs/robots.md). It is parsed with the
linkage loader's YAML stage (positions of every field, units) and validated by the pydantic
models below; every problem is a located error `file:line:col: field: message`. Design
problems found later (an unreachable pose, a leg beyond its stroke, a singular
configuration on the trajectory, a negative counterweight) are located at the field the
designer changes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from compiler.errors import DesignError, SourceMap, SpecError, diagnostic
from compiler.spec.model_base import (
    DESCRIPTION_MAX_LENGTH,
    Angle,
    Length,
    Name,
    NonNegativeInertia,
    PositiveLength,
    PositiveMass,
    Quantity,
    SpecVersion,
)

Time = Annotated[float, Quantity("time", ge=0)]
Number = Annotated[float, Quantity(None)]
Fraction = Annotated[float, Quantity(None)]


class _M(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Triangle(_M):
    radius: PositiveLength = Field(description="distance of the three joints from the centre")
    angles: list[Angle] = Field(min_length=3, max_length=3, description="their directions")


class PlatformSpec(Triangle):
    mass: PositiveMass
    inertia: NonNegativeInertia = Field(description="about its centre of mass P")


class LegLinkSpec(_M):
    mass: PositiveMass
    inertia: NonNegativeInertia
    com: Length = Field(description="along the leg (A_i -> C_i) from the link's joint")


class LegSpec(_M):
    cylinder: LegLinkSpec = Field(description="pivoted at A_i; com from A_i")
    rod: LegLinkSpec = Field(description="pinned to the platform at C_i; com from C_i")
    stroke: list[PositiveLength] = Field(min_length=2, max_length=2)


class IdlerLinkSpec(_M):
    length: PositiveLength
    mass: PositiveMass
    inertia: NonNegativeInertia
    com: Fraction = Field(description="fraction of the length from the first joint")


class IdlerSpec(_M):
    pivot: list[Length] = Field(min_length=2, max_length=2, description="E on the base")
    elbow: Literal[1, -1] = 1
    link5: IdlerLinkSpec
    link6: IdlerLinkSpec


class SRLinkSpec(_M):
    mass: PositiveMass
    inertia: NonNegativeInertia | None = Field(
        default=None, description="link 1: given; link 2: solved (the inertia condition)"
    )
    com: Fraction = Field(description="fraction of the length from the first joint")


class ScottRussellSpec(_M):
    length: PositiveLength = Field(description="|A_iB_i| = |B_iC_i|")
    elbow: Literal[1, -1] = 1
    link1: SRLinkSpec
    link2: SRLinkSpec


class WaypointSpec(_M):
    t: Time
    x: Length
    y: Length
    phi: Angle


class TrajectorySpec(_M):
    waypoints: list[WaypointSpec] = Field(min_length=2)
    samples: int = Field(default=101, ge=3, le=100000)


class RobotSpecModel(_M):
    kind: Literal["3-RPR"]
    base: Triangle
    platform: PlatformSpec
    leg: LegSpec
    idler: IdlerSpec | None = None  # strategy idler-loop
    scott_russell: ScottRussellSpec | None = None  # strategy scott-russell-legs
    trajectory: TrajectorySpec


class CounterweightPositions(_M):
    cylinder: Length = Field(description="from A_i along the leg")
    rod: Length = Field(description="from C_i along the leg")
    link5: Fraction | None = None  # idler-loop: fraction of E -> F
    link6: Fraction | None = None  # idler-loop: fraction of F -> P
    link1: Fraction | None = None  # scott-russell-legs: fraction of A -> B
    link2: Fraction | None = None  # scott-russell-legs: fraction of B -> C


NEEDS = {
    "idler-loop": ("robot.idler", ("link5", "link6")),
    "scott-russell-legs": ("robot.scott_russell", ("link1", "link2")),
}


class RobotBalance(_M):
    strategy: Literal["idler-loop", "scott-russell-legs"]
    counterweights: CounterweightPositions
    disc_mass: PositiveMass = 0.1
    reference: Literal["none", "section-3.1.2", "section-3.2.4"] = Field(
        default="none", description="compare the derived values with the paper's printed ones"
    )


class RobotVerify(_M):
    random_states: int = Field(default=64, ge=8, le=100000)
    spread: PositiveLength = 0.01
    seed: int = Field(default=1, ge=0, le=2**63 - 1)  # numpy seeds are >= 0
    tolerance: Annotated[float, Quantity(None, gt=0)] = 1e-9


class RobotSpecV1(_M):
    spec_version: Annotated[int, SpecVersion()]
    name: Name
    description: str = Field(default="", max_length=DESCRIPTION_MAX_LENGTH)
    robot: RobotSpecModel
    balance: RobotBalance
    verify: RobotVerify = RobotVerify()


@dataclass(frozen=True)
class LoadedRobot:
    spec: RobotSpecV1
    raw: dict[str, Any]  # the spec as parsed (recorded in design.json)
    file: str
    source_map: SourceMap

    def error(self, fld: str, message: str) -> DesignError:
        return DesignError([diagnostic(self.file, self.source_map, fld, message)])


def is_robot_text(data: Any) -> bool:
    return isinstance(data, dict) and "robot" in data


def load_robot_text(text: str, path: str) -> LoadedRobot:
    from compiler.spec.loader import validate_document

    spec, data, smap = validate_document(text, path, RobotSpecV1)
    ts = [w.t for w in spec.robot.trajectory.waypoints]
    for k in range(1, len(ts)):
        if not ts[k] > ts[k - 1]:
            raise SpecError(
                [
                    diagnostic(
                        path,
                        smap,
                        f"robot.trajectory.waypoints[{k}].t",
                        f"must be after waypoint {k - 1}'s time ({ts[k - 1]:g} s)",
                    )
                ]
            )
    section, cws = NEEDS[spec.balance.strategy]
    part = section.split(".")[1]
    missing = []
    if getattr(spec.robot, part) is None:
        missing.append(("robot", f"{part}: required by strategy {spec.balance.strategy}"))
    for cw in cws:
        if getattr(spec.balance.counterweights, cw) is None:
            missing.append(
                ("balance.counterweights", f"{cw}: required by strategy {spec.balance.strategy}")
            )
    if missing:
        raise SpecError([diagnostic(path, smap, f, m) for f, m in missing])
    lo, hi = spec.robot.leg.stroke
    if not lo < hi:
        raise SpecError(
            [diagnostic(path, smap, "robot.leg.stroke", "expected [shortest, longest]")]
        )
    return LoadedRobot(spec, data, path, smap)


def triangle(t: Triangle) -> tuple[complex, complex, complex]:
    return tuple(t.radius * complex(math.cos(a), math.sin(a)) for a in t.angles)  # type: ignore[return-value]
