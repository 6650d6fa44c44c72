"""The paper's printed values for the robots (Briot & Arakelian 2016, section 3), and why
the derived values differ (docs/robots.md). Only for comparison in the design record."""

from __future__ import annotations

# (quantity, printed value, unit, reason the derived value differs)
SECTION_3_1_2: tuple[tuple[str, float, str, str], ...] = (
    ("m_cw1", 0.75, "kg", "agrees when r1 = 0.5 (the printed r1 = 2 gives 3 kg)"),
    (
        "m_cw2",
        0.37,
        "kg",
        "agrees with the counterweight beyond C_i; at the printed r_cw2 = -0.5 the "
        "momentum needs -0.123 kg",
    ),
    ("m_cw5", 6.92, "kg", "the printed m_cw5 and m_cw6 are exchanged (eq. 65 exactly)"),
    ("m_cw6", 21.66, "kg", "exchanged with m_cw5; the rest is rounding"),
    (
        "I_cr1",
        0.01917,
        "kg m^2",
        "not reproduced by eq. (69) with r1 = 0.5 nor 2; the derived value is the "
        "momentum's coefficient of each leg angle rate",
    ),
    ("I_cr2", 0.02665, "kg m^2", "two digits swapped in print: I_p + 3 (m2 + m_cw2) l_CP^2"),
    ("I_cr3", 0.18169, "kg m^2", "K6 + 2 I_cr2 with the exact m_cw6 and I_cr2"),
    ("I_cr4", 0.72781, "kg m^2", "K5 + 2 I_cr3: carries the differences of I_cr3 and m_cw5"),
)
REFERENCES = {"section-3.1.2": SECTION_3_1_2}
CONVENTIONAL_COUNTER_ROTATIONS = 6  # a conventional reactionless 3-RPR (section 3.1)
