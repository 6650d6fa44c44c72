"""Tables of values printed in a publication, for designs that reproduce one of its
examples: a spec names the table in `balance.references.printed`, and the references
pass (compiler/passes/references.py) compares every row with the design values it names.
Each row holds the printed symbol and value, the design values it corresponds to (the
names of the shipped spec's bodies and discs: one printed value may stand for the same
value on each of several legs), and why the derived value differs when it does
(docs/robots.md, docs/papers.md). These are comparisons only: no derived value is taken
from here.

Briot & Arakelian 2016, section 3: the planar parallel robot with prismatic legs made
reactionless by an idler loop (section 3.1.2, specs/rpr3_idler.yaml) and by Scott-Russell
legs (section 3.2.4, specs/rpr3_scott_russell.yaml)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class PrintedValue:
    symbol: str  # as printed: "m_cw5"
    value: float  # in SI units
    unit: str  # "kg", "kg m^2"
    design_values: tuple[str, ...]  # the design values it is compared with
    reason: str  # why the derived value differs (empty: it should agree)


@dataclass(frozen=True)
class PrintedTable:
    reference: str  # how the derivation cites it (with each row's symbol)
    rows: tuple[PrintedValue, ...]


def _legs(pattern: str) -> tuple[str, ...]:
    return tuple(pattern.format(i) for i in (1, 2, 3))


_IDLER = PrintedTable(
    "sec. 3.1.2",
    (
        PrintedValue(
            "m_cw1",
            0.75,
            "kg",
            _legs("counterweight.cylinder{}.mass"),
            "agrees when `r1 = 0.5` (the printed `r1 = 2` gives 3 kg)",
        ),
        PrintedValue(
            "m_cw2",
            0.37,
            "kg",
            _legs("counterweight.rod{}.mass"),
            "agrees with the counterweight beyond `C_i`; at the printed `r_cw2 = -0.5` the "
            "momentum needs `-0.123 kg`",
        ),
        PrintedValue(
            "m_cw5",
            6.92,
            "kg",
            ("counterweight.link5.mass",),
            "the printed `m_cw5` and `m_cw6` are exchanged (eq. 65 exactly)",
        ),
        PrintedValue(
            "m_cw6",
            21.66,
            "kg",
            ("counterweight.link6.mass",),
            "exchanged with `m_cw5`; the rest is rounding",
        ),
        PrintedValue(
            "I_cr1",
            0.01917,
            "kg m^2",
            _legs("disc.cr1_{}.inertia"),
            "not reproduced by eq. (69) with `r1 = 0.5` nor 2; the derived value is the "
            "momentum's coefficient of each leg angle rate",
        ),
        PrintedValue(
            "I_cr2",
            0.02665,
            "kg m^2",
            ("disc.cr2.inertia",),
            "two digits swapped in print: `I_p + 3 (m2 + m_cw2) l_CP^2`",
        ),
        PrintedValue(
            "I_cr3",
            0.18169,
            "kg m^2",
            ("disc.cr3.inertia",),
            "`K6 + 2 I_cr2` with the exact `m_cw6` and `I_cr2`",
        ),
        PrintedValue(
            "I_cr4",
            0.72781,
            "kg m^2",
            ("disc.cr4.inertia",),
            "`K5 + 2 I_cr3`: carries the differences of `I_cr3` and `m_cw5`",
        ),
    ),
)

_SCOTT_RUSSELL_LEGS = PrintedTable(
    "sec. 3.2.4",
    (
        PrintedValue(
            "m_cw1",
            3.17,
            "kg",
            _legs("counterweight.sr_a{}.mass"),
            "`(m1 r1 + m2 + m_cw2 + m3 + m_p/3) / 0.5` with the derived `m_cw2`; the printed "
            "value follows from no consistent set",
        ),
        PrintedValue(
            "m_cw2",
            11.71,
            "kg",
            _legs("counterweight.sr_b{}.mass"),
            "`(m2 r2 + m3 + m_p/3) / 1`: eq. (88) without `m_cw3` (next row)",
        ),
        PrintedValue(
            "m_cw3",
            0.33,
            "kg",
            _legs("counterweight.rod{}.mass"),
            "the piston's centre of mass with `m_p/3` at `C_i` is at `C_i` already "
            "(`r3 = 0`): `m_cw3 = -m3 r3 / r_cw3 = 0` (eq. 83); eq. (88) adds `m_p/3`, which "
            "the momentum does not support (unique solve)",
        ),
        PrintedValue(
            "m_cw4",
            0.75,
            "kg",
            _legs("counterweight.cylinder{}.mass"),
            "agrees when `r4 = 0.5` (the printed `r4 = 4` gives 6 kg)",
        ),
        PrintedValue(
            "I_S2",
            0.58389,
            "kg m^2",
            _legs("body.sr_b{}.inertia"),
            "the inertia condition (eq. 88, with `m_cw2 r_cw2^2` as eq. 86; eq. 79 prints "
            "`m_cw1 r_cw1^2`) with the derived counterweights; the listed value leaves a "
            "moment",
        ),
        PrintedValue(
            "I_cr",
            1.56907,
            "kg m^2",
            _legs("disc.cr{}.inertia"),
            "the momentum's coefficient of each leg angle rate; eq. (88)'s `I_cr` with the "
            "derived values adds `(m_p/3) l3^2`, a term the momentum does not contain",
        ),
    ),
)

# the names a spec may give in balance.references.printed
TABLES: dict[str, PrintedTable] = {
    "briot-arakelian-2016/3.1.2": _IDLER,
    "briot-arakelian-2016/3.2.4": _SCOTT_RUSSELL_LEGS,
}
