"""What the loader hands to the rest of the compiler: the IR plus the typed settings of
the spec's `balance:` and `verify:` sections (all values in SI)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from compiler.ir.mechanism import Mechanism
from compiler.ir.rules import Rule


@dataclass(frozen=True)
class CounterweightRequest:
    """A counterweight the designer asks for on `body`: give its distance from the body's
    frame origin (`radius`, the pass solves mass and direction) or its mass (`mass`, the
    pass solves radius and direction)."""

    body: str
    radius: float | None = None
    mass: float | None = None
    radius_of_gyration: float = 0.0  # of the counterweight about its own centre
    position: tuple[float, float] | None = None  # strategy "given": as built, body frame


@dataclass(frozen=True)
class AddedLink:
    """A link of an added Assur group, in-line: its centre of mass at `com` from its
    proximal joint along the link (the slider of an RRP group: length 0, com 0)."""

    name: str
    length: float
    com: float
    mass: float
    radius_of_gyration: float | None = None  # solved by the moment-balancing pass


@dataclass(frozen=True)
class AssurGroupConfig:
    """Briot & Arakelian section 2: an RRR or RRP group added to the rocker `attach_to`.

    alpha: angle from C->B to C->P2 (RRR) or C->D (RRP), counter-clockwise, rad; None when
    `optimize` names the criterion that picks it ("peak-input-torque").
    RRR: `link` = link 4 (P2-P2'), `other` = link 5 (P3-P2'); P3 at C + l4 along the base
    direction O->C (eqs. 12-13: l3' = l5, e = l4).
    RRP: `link` = link 4 (D-E), `other` = the slider 5 on a guide through C at
    `guide_angle` (relative to the base direction O->C; 0: along it, which reproduces the
    paper's admissible bands of alpha); l3' = l4 (eq. 38).
    coupler_pendulum: "set" gives the coupler the radius of gyration of eq. (28);
    "require" rejects a coupler that is not a physical pendulum.
    """

    kind: str  # "RRR" | "RRP"
    attach_to: str
    link: AddedLink
    other: AddedLink
    alpha: float | None = None
    optimize: str | None = None
    guide_angle: float = 0.0
    coupler_pendulum: str = "set"
    sweep_points: int = 181
    # least transmission angle of the added group over the motion: the angle at its middle
    # joint (RRR: between links 4 and 5; RRP: between link 4 and the guide's normal), which
    # equals the angle between its arm (C->P2, C->D) and its singular direction. The
    # group's Jacobian is singular where it vanishes (the branches meet) and its velocity
    # gain is 1/sin of it: 5.8 at 10 deg, 29 at 2 deg (accelerations ~1/sin^3: 190 vs 2.4e4)
    singularity_margin: float = 0.17453292519943295  # 10 deg


@dataclass(frozen=True)
class DiscRequest:
    """A counter-rotating disc the designer places: axle at point `at` of `carrier`,
    turned relative to the carrier by `ratio` times the relative angle of `drive_joint`
    (body_b minus body_a) or of the disc `drive_disc`; its axial inertia is solved."""

    name: str
    carrier: str
    at: str
    ratio: float
    drive_joint: str | None = None
    drive_disc: str | None = None
    mass: float = 1.0


@dataclass(frozen=True)
class CounterRotationConfig:
    """Strategy counter-rotations: `discs` as placed by the spec (empty: the pass places
    its default arrangement); `compare`: other complete solutions of the same mechanism
    (label, balance settings) that the design record compares with."""

    discs: tuple[DiscRequest, ...] = ()
    disc_mass: float = 1.0  # of the default arrangement's discs
    compare: tuple[tuple[str, BalanceConfig], ...] = ()


@dataclass(frozen=True)
class AnyMotionConfig:
    """The disc that makes a constant-speed moment-balanced design reactionless for any
    motion: on ground at point `at` (None: the input joint's), geared to the input joint
    by `ratio` (inertia solved) or of axial `inertia` (ratio solved; neither: ratio -1)."""

    name: str = "any_motion_disc"
    at: str | None = None
    ratio: float | None = None
    inertia: float | None = None
    mass: float = 1.0


@dataclass(frozen=True)
class MomentumCounterweight:
    """Strategy momentum: a counterweight at `position` (body frame) of `body`, its mass
    given or (None) solved."""

    body: str
    position: tuple[float, float]
    mass: float | None = None


@dataclass(frozen=True)
class MomentumDisc:
    """Strategy momentum: a counter-rotating disc (as DiscRequest), its axial inertia and
    its mass each given or (None) solved."""

    name: str
    carrier: str
    at: str
    ratio: float
    drive_joint: str | None = None
    drive_disc: str | None = None
    inertia: float | None = None
    mass: float | None = None


@dataclass(frozen=True)
class MomentumConfig:
    """Strategy momentum (compiler/passes/momentum_balancing.py): the claims to meet and
    the balancing elements whose unknown values the momentum synthesis solves;
    `inertias`: bodies whose inertia about their centre of mass is solved."""

    claims: tuple[str, ...]
    counterweights: tuple[MomentumCounterweight, ...] = ()
    discs: tuple[MomentumDisc, ...] = ()
    inertias: tuple[str, ...] = ()


@dataclass(frozen=True)
class BalanceConfig:
    strategy: str  # "counterweights", "assur-rrr", "assur-rrp", "given", "counter-rotations"
    counterweights: tuple[CounterweightRequest, ...]
    assur: AssurGroupConfig | None = None  # for the assur-* strategies
    # published values to compare with: design-value name -> SI value
    references: Mapping[str, float] = field(default_factory=dict)
    printed_references: str | None = None  # a table of compiler/references/printed_tables
    counter_rotation: CounterRotationConfig | None = None  # strategy counter-rotations
    any_motion: AnyMotionConfig | None = None  # assur-*: the disc for the any-motion claim
    momentum: MomentumConfig | None = None  # strategy momentum
    # structural rules (compiler/ir/rules.py) run before the synthesis passes, in order
    rules: tuple[Rule, ...] = ()


@dataclass(frozen=True)
class Tolerances:
    # exact check (Drake momentum along the kinematic motion): balanced / original peak
    force_ratio: float = 1e-9
    moment_ratio: float = 1e-9  # applied only by strategies that balance the moment
    # dynamic check (SAP simulation, regularised constraints: first order in time_step)
    dynamic_force_ratio: float = 2e-2
    # the same ratio with the O(dt) error removed (Richardson: 2 F(dt/2) - F(dt), sample
    # by sample): 4e-5 to 7e-4 on the shipped specs, 1.3e-2 with a 10 % counterweight error
    extrapolated_force_ratio: float = 2e-3
    dynamic_time_step: float = 1e-4


@dataclass(frozen=True)
class RandomStates:
    """`balance verify`'s random states: `draws` seeded draws, each moving the inputs from a
    sample of the drive by up to `spread` of each input's range of motion; at least
    half of them must assemble."""

    draws: int = 64
    spread: float = 0.25
    seed: int = 20161

    @property
    def min_accepted(self) -> int:
        return self.draws // 2


@dataclass(frozen=True)
class VerifyConfig:
    cycles: int = 1  # crank turns simulated in the dynamic check
    samples: int = 360  # crank positions per turn in the exact check
    tolerances: Tolerances = Tolerances()
    random_states: RandomStates = RandomStates()


@dataclass(frozen=True)
class LoadedSpec:
    path: str  # as given on the command line (used in diagnostics)
    name: str
    description: str
    mechanism: Mechanism  # not yet decomposed (dyads empty)
    balance: BalanceConfig
    verify: VerifyConfig
    source_map: Mapping[str, tuple[int, int]] = field(default_factory=dict, compare=False)
    # the spec as plain data, values normalised to SI floats (design.json echoes it)
    inputs: Mapping[str, Any] = field(default_factory=dict, compare=False)
    # fields the spec's shorthands generated -> (the shorthand's field, the leg): design
    # errors at a generated field are reworded at the shorthand (compiler/spec/sugar/)
    origins: Mapping[str, tuple[str, int]] = field(default_factory=dict, compare=False)
