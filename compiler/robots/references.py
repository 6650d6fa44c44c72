"""The paper's printed values for the robots (Briot & Arakelian 2016, section 3), and why
the derived values differ (docs/robots.md). Only for comparison in the design record."""

from __future__ import annotations

# (quantity, printed value, unit, reason the derived value differs)
SECTION_3_1_2: tuple[tuple[str, float, str, str], ...] = (
    ("m_cw1", 0.75, "kg", "agrees when `r1 = 0.5` (the printed `r1 = 2` gives 3 kg)"),
    (
        "m_cw2",
        0.37,
        "kg",
        "agrees with the counterweight beyond `C_i`; at the printed `r_cw2 = -0.5` the "
        "momentum needs `-0.123 kg`",
    ),
    ("m_cw5", 6.92, "kg", "the printed `m_cw5` and `m_cw6` are exchanged (eq. 65 exactly)"),
    ("m_cw6", 21.66, "kg", "exchanged with `m_cw5`; the rest is rounding"),
    (
        "I_cr1",
        0.01917,
        "kg m^2",
        "not reproduced by eq. (69) with `r1 = 0.5` nor 2; the derived value is the "
        "momentum's coefficient of each leg angle rate",
    ),
    ("I_cr2", 0.02665, "kg m^2", "two digits swapped in print: `I_p + 3 (m2 + m_cw2) l_CP^2`"),
    ("I_cr3", 0.18169, "kg m^2", "`K6 + 2 I_cr2` with the exact `m_cw6` and `I_cr2`"),
    ("I_cr4", 0.72781, "kg m^2", "`K5 + 2 I_cr3`: carries the differences of `I_cr3` and `m_cw5`"),
)
SECTION_3_2_4: tuple[tuple[str, float, str, str], ...] = (
    (
        "m_cw1",
        3.17,
        "kg",
        "`(m1 r1 + m2 + m_cw2 + m3 + m_p/3) / 0.5` with the derived `m_cw2`; the printed value "
        "follows from no consistent set",
    ),
    ("m_cw2", 11.71, "kg", "`(m2 r2 + m3 + m_p/3) / 1`: eq. (88) without `m_cw3` (next row)"),
    (
        "m_cw3",
        0.33,
        "kg",
        "the piston's centre of mass with `m_p/3` at `C_i` is at `C_i` already (`r3 = 0`): "
        "`m_cw3 = -m3 r3 / r_cw3 = 0` (eq. 83); eq. (88) adds `m_p/3`, which the momentum "
        "does not support (unique solve)",
    ),
    ("m_cw4", 0.75, "kg", "agrees when `r4 = 0.5` (the printed `r4 = 4` gives 6 kg)"),
    (
        "I_S2",
        0.58389,
        "kg m^2",
        "the inertia condition (eq. 88, with `m_cw2 r_cw2^2` as eq. 86; eq. 79 prints "
        "`m_cw1 r_cw1^2`) with the derived counterweights; the listed value leaves a moment",
    ),
    (
        "I_cr",
        1.56907,
        "kg m^2",
        "the momentum's coefficient of each leg angle rate; eq. (88)'s `I_cr` with the "
        "derived values adds `(m_p/3) l3^2`, a term the momentum does not contain",
    ),
)
REFERENCES = {"section-3.1.2": SECTION_3_1_2, "section-3.2.4": SECTION_3_2_4}
CONVENTIONAL = "six counter-rotations in a conventional reactionless 3-RPR (section 3.1)"
CONVENTIONAL_COUNTER_ROTATIONS = 6  # a conventional reactionless 3-RPR (section 3.1)
