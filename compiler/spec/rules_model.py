"""Pydantic models of `balance.rules`: structural rules that add bodies and joints before
the strategy's synthesis (docs/spec.md, "Structural rules"). Each list item is a mapping
with one key, the rule's name."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import ConfigDict, Field, model_validator

from compiler.spec.model_base import (
    Length,
    Name,
    NotNull,
    OptNonNegativeInertia,
    OptNonNegativeLength,
    PositiveLength,
    PositiveMass,
    Reference,
    SpecModel,
    _exactly_one,
    _one_of_schema,
    describe,
)

Elbow = Literal["left", "right"]


class DyadLinkSpec(SpecModel):
    """An added link whose length the rule fixes; its frame has its origin at its first
    joint and its x axis towards its second joint."""

    model_config = ConfigDict(json_schema_extra=_one_of_schema("inertia", "radius_of_gyration"))

    name: Name = Field(description="name of the new body")
    mass: PositiveMass = Field(description=describe("mass of the link, > 0", "mass"))
    com: Length = Field(
        description=describe("centre of mass from its first joint, along the link", "length")
    )
    inertia: OptNonNegativeInertia = Field(
        default=None,
        description=describe("about its centre of mass, >= 0 (or radius_of_gyration)", "inertia"),
    )
    radius_of_gyration: OptNonNegativeLength = Field(
        default=None,
        description=describe("about its centre of mass, >= 0 (or inertia)", "length"),
    )

    @model_validator(mode="after")
    def _inertia_given_once(self) -> DyadLinkSpec:
        _exactly_one(self, "inertia", "radius_of_gyration")
        return self


class RuleLinkSpec(DyadLinkSpec):
    length: PositiveLength = Field(description=describe("distance between its joints", "length"))


class IdlerDyadSpec(SpecModel):
    """Two links and three revolute joints from a ground point to a point of a moving body
    (an idler loop between base and platform)."""

    pivot: Name = Field(description="the ground point the first link turns about")
    to: Reference = Field(description="body.point: where the second link is pinned")
    elbow: Elbow = Field(
        description="the middle joint on the left or the right of the line pivot -> to"
    )
    links: Annotated[list[RuleLinkSpec], Field(min_length=2, max_length=2)] = Field(
        description="[from the pivot, to the body]"
    )


class ScottRussellDyadSpec(SpecModel):
    """On each prismatic leg, two links of equal length from the pivot of its guide line to
    the slider's point (a Scott-Russell mechanism)."""

    legs: Annotated[list[Name], Field(min_length=1)] = Field(
        description="prismatic joints, one dyad each (links suffixed 1, 2, ... if several)"
    )
    length: PositiveLength = Field(description=describe("of each link, |AB| = |BC|", "length"))
    elbow: Elbow = Field(description="B on the left or the right of the line A -> C")
    links: Annotated[list[DyadLinkSpec], Field(min_length=2, max_length=2)] = Field(
        description="[link 1 from the pivot A, link 2 to the slider's point C]"
    )


class RuleSpec(SpecModel):
    model_config = ConfigDict(json_schema_extra=_one_of_schema("idler_dyad", "scott_russell_dyad"))

    idler_dyad: Annotated[IdlerDyadSpec | None, NotNull()] = Field(
        default=None, description="an idler loop between ground and a moving body"
    )
    scott_russell_dyad: Annotated[ScottRussellDyadSpec | None, NotNull()] = Field(
        default=None, description="Scott-Russell links on prismatic legs"
    )

    @model_validator(mode="after")
    def _one_rule(self) -> RuleSpec:
        _exactly_one(self, "idler_dyad", "scott_russell_dyad")
        return self

    @property
    def key(self) -> str:
        return "idler_dyad" if self.idler_dyad is not None else "scott_russell_dyad"


RulesField = Annotated[list[RuleSpec] | None, NotNull(), Field(min_length=1)]
RULES_DESCRIPTION = (
    "structural rules that add bodies and joints before the synthesis, in order "
    "(idler_dyad, scott_russell_dyad)"
)
