"""What a balanced design claims, and so what `verify` must check.

A strategy declares its claims (compiler/passes/registry.py); the design record carries
them, and the verification criteria follow the claims, not the strategy's name.
"""

from __future__ import annotations

from typing import Literal

Claim = Literal[
    "shaking_force", "shaking_moment", "shaking_moment_any_motion", "decoupled_dynamics"
]

SHAKING_FORCE: Claim = "shaking_force"  # the frame receives no force (linear momentum const.)
SHAKING_MOMENT: Claim = "shaking_moment"  # nor a moment (angular momentum constant)
DECOUPLED_DYNAMICS: Claim = "decoupled_dynamics"  # serial arms: tau_i = k_i q_i''
# Optional, stronger than SHAKING_MOMENT: the angular momentum vanishes in every state, so
# the frame receives no moment under any motion (start-up, braking, servo laws), not only
# at constant input speed (strategy counter-rotations: H = 0); verify checks random states.
SHAKING_MOMENT_ANY_MOTION: Claim = "shaking_moment_any_motion"

ALL_CLAIMS: tuple[Claim, ...] = (
    SHAKING_FORCE,
    SHAKING_MOMENT,
    SHAKING_MOMENT_ANY_MOTION,
    DECOUPLED_DYNAMICS,
)
