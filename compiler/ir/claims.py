"""What a balanced design claims, and so what `verify` must check.

A strategy declares its claims (compiler/passes/registry.py); the design record carries
them, and the verification criteria follow the claims, not the strategy's name.
"""

from __future__ import annotations

from typing import Literal

Claim = Literal[
    "shaking_force",
    "shaking_moment_constant_speed",
    "shaking_moment_any_motion",
    "decoupled_dynamics",
]

# The frame receives no force, for any motion (the centre of mass stays still).
SHAKING_FORCE: Claim = "shaking_force"
# Nor a moment while the input turns at constant speed: H = c * crank speed is constant
# then, but the frame receives c * crank acceleration otherwise (the Assur strategies).
SHAKING_MOMENT_CONSTANT_SPEED: Claim = "shaking_moment_constant_speed"
SHAKING_MOMENT: Claim = SHAKING_MOMENT_CONSTANT_SPEED  # the name before the split
# Names design.json files of earlier versions used, and what they mean now.
LEGACY_CLAIMS: dict[str, Claim] = {"shaking_moment": SHAKING_MOMENT_CONSTANT_SPEED}
DECOUPLED_DYNAMICS: Claim = "decoupled_dynamics"  # serial arms: tau_i = k_i q_i''
# Optional, stronger than SHAKING_MOMENT: the angular momentum vanishes in every state, so
# the frame receives no moment under any motion (start-up, braking, servo laws), not only
# at constant input speed (strategy counter-rotations: H = 0); verify checks random states.
SHAKING_MOMENT_ANY_MOTION: Claim = "shaking_moment_any_motion"

ALL_CLAIMS: tuple[Claim, ...] = (
    SHAKING_FORCE,
    SHAKING_MOMENT_CONSTANT_SPEED,
    SHAKING_MOMENT_ANY_MOTION,
    DECOUPLED_DYNAMICS,
)
