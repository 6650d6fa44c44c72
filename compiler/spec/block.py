"""Spec format of the Scott-Russell building block (a 1-dof slider-crank with a = 0 and
l_AB = l_BC, driven by its crank), and its loader (located errors as compiler/spec/loader)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from compiler.errors import DesignError, SourceMap, diagnostic
from compiler.spec.model_base import (
    DESCRIPTION_MAX_LENGTH,
    Angle,
    Name,
    NonNegativeInertia,
    NonZeroSpeed,
    PositiveLength,
    PositiveMass,
    Quantity,
    SpecVersion,
)

Fraction = Annotated[float, Quantity(None)]


class _M(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Link(_M):
    mass: PositiveMass
    inertia: NonNegativeInertia | None = None
    com: Fraction = Field(description="fraction of the length from the first joint")


class Slider(_M):
    mass: PositiveMass
    inertia: NonNegativeInertia


class BlockInput(_M):
    angle: Angle = 0.0
    speed: NonZeroSpeed


class BlockModel(_M):
    kind: Literal["scott-russell"]
    length: PositiveLength = Field(description="l_AB = l_BC")
    crank: Link
    rod: Link = Field(description="its inertia is solved (the inertia condition)")
    slider: Slider
    input: BlockInput


class BlockCounterweights(_M):
    crank: Fraction = Field(description="r_cw1: A M1 = r_cw1 AB")
    rod: Fraction = Field(description="r_cw2: B M2 = r_cw2 BC")


class Compare(_M):
    """The conventional solution it is compared with: the same crank and masses, the
    guide offset by `offset`, a rod of `rod_length` (strategy counter-rotations)."""

    offset: PositiveLength
    rod_length: PositiveLength
    rod_inertia: NonNegativeInertia
    disc_mass: PositiveMass = 0.1


class BlockBalance(_M):
    strategy: Literal["scott-russell"]
    counterweights: BlockCounterweights
    compare: Compare | None = None


class BlockVerify(_M):
    samples: int = Field(default=360, ge=8, le=100000)
    random_states: int = Field(default=64, ge=8, le=100000)
    spread: Annotated[float, Quantity("angle", gt=0)] = 0.5
    seed: int = Field(default=1, ge=0, le=2**63 - 1)  # numpy seeds are >= 0
    tolerance: Annotated[float, Quantity(None, gt=0)] = 1e-9


class BlockSpecV1(_M):
    spec_version: Annotated[int, SpecVersion()]
    name: Name
    description: str = Field(default="", max_length=DESCRIPTION_MAX_LENGTH)
    block: BlockModel
    balance: BlockBalance
    verify: BlockVerify = BlockVerify()


@dataclass(frozen=True)
class LoadedBlock:
    spec: BlockSpecV1
    raw: dict[str, Any]  # the spec as parsed (recorded in design.json)
    file: str
    source_map: SourceMap

    def error(self, fld: str, message: str) -> DesignError:
        return DesignError([diagnostic(self.file, self.source_map, fld, message)])


def load_block_text(text: str, path: str) -> LoadedBlock:
    from compiler.spec.loader import validate_document

    spec, data, smap = validate_document(text, path, BlockSpecV1)
    return LoadedBlock(spec, data, path, smap)
