"""How every CSV balance writes names its columns (documented in docs/outputs.md): the
quantity, then its SI unit as a suffix, `<quantity>_<unit>` (`alpha_deg`, `fx_balanced_N`,
`mz_original_Nm`, `added_inertia_kgm2`). A dimensionless column carries no suffix and is
one of: a count or index (`index`, `sample`), a 0/1 flag (`admissible`, `feasible`,
`balanced`, ...), a ratio (`..._ratio`), or text (`reason`)."""

from __future__ import annotations

# unit as written in the column metadata and on plot axes -> its column suffix
SUFFIX: dict[str, str] = {
    "s": "s",
    "rad": "rad",
    "deg": "deg",
    "m": "m",
    "kg": "kg",
    "N": "N",
    "N m": "Nm",
    "kg m^2": "kgm2",
    "rad/s": "rad_s",
    "rad/s^2": "rad_s2",
}
DIMENSIONLESS = ("1", "bool", "text")


def column(quantity: str, unit: str) -> str:
    """The column name of `quantity` in `unit` (a key of SUFFIX, or dimensionless)."""
    if unit in DIMENSIONLESS:
        return quantity
    return f"{quantity}_{SUFFIX[unit]}"
