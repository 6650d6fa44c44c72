"""Input motion laws of a crank drive: what the crank's angle, speed and acceleration are
over time.

- `constant_speed`: omega = w.
- `servo`: periodic within a turn, the speed a function of the crank angle travelled
  x = theta - theta0: omega = w r(x), r(x) = a0 + sum_k (a_k cos k x + b_k sin k x) > 0
  (a speed-ratio harmonic, or a table of speed ratios at evenly spaced crank angles,
  interpolated by its trigonometric interpolant: smooth and periodic). Then
  alpha = d omega/dt = omega d omega/dtheta = w^2 r r', and the time to reach x is
  t(x) = R(x) / w with R(x) = int_0^x dx / r, written exactly from the Fourier series of
  1/r (computed by FFT to round-off); the turn takes T = 2 pi c0 / |w|, c0 the mean of 1/r.
- `start_up`: from rest to w in `ramp_time` (half-cosine ramp): omega = w (1 - cos(pi t/T))/2,
  alpha = w pi/(2T) sin(pi t/T); at rest before t = 0, at w after T.
- `braking`: from w to rest in `ramp_time`: omega = w (1 + cos(pi t/T))/2; at w before t = 0,
  at rest after T.

Pure numpy: read by the kinematics, the passes, the design record and `balance verify`
(which rebuilds the law from design.json's drive block alone).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

R = NDArray[np.float64]
LawKind = Literal["constant_speed", "servo", "start_up", "braking"]
LAW_KINDS: tuple[LawKind, ...] = ("constant_speed", "servo", "start_up", "braking")
FFT_POINTS = 1024  # samples of 1/r per turn for its Fourier series (spectral accuracy)
NEWTON_ITERATIONS = 60


@dataclass(frozen=True)
class DriveLaw:
    kind: LawKind = "constant_speed"
    # servo: r(x) = a0 + sum (a_k cos k x + b_k sin k x); (order, a_k, b_k)
    a0: float = 1.0
    harmonics: tuple[tuple[int, float, float], ...] = ()
    table: tuple[float, ...] = ()  # the spec's table of speed ratios, if given so (record)
    ramp_time: float = 0.0  # s, start_up / braking

    @property
    def constant(self) -> bool:
        return self.kind == "constant_speed"

    # ---- servo ----
    def ratio(self, x: R | float) -> tuple[R, R]:
        """r(x) and r'(x)."""
        x = np.asarray(x, dtype=float)
        r = np.full_like(x, self.a0)
        dr = np.zeros_like(x)
        for k, a, b in self.harmonics:
            c, s = np.cos(k * x), np.sin(k * x)
            r = r + a * c + b * s
            dr = dr + k * (b * c - a * s)
        return r, dr

    def _inverse_series(self) -> tuple[float, R, R]:
        """1/r = c0 + sum_k (p_k cos k x + q_k sin k x), k = 1..N/2-1."""
        n = FFT_POINTS
        x = 2.0 * math.pi * np.arange(n) / n
        r, _ = self.ratio(x)
        f = np.fft.rfft(1.0 / r) / n
        c0 = float(f[0].real)
        p = 2.0 * f[1 : n // 2].real
        q = -2.0 * f[1 : n // 2].imag
        return c0, p, q

    def travel_integral(self, x: R) -> R:
        """R(x) = int_0^x dx / r (exact from the series of 1/r)."""
        c0, p, q = self._inverse_series()
        k = np.arange(1, p.shape[0] + 1)
        xs = np.asarray(x, dtype=float)[..., None]
        return np.asarray(
            c0 * xs[..., 0] + np.sum((p * np.sin(k * xs) - q * (np.cos(k * xs) - 1.0)) / k, -1)
        )

    def ratio_range(self, n: int = 4096) -> tuple[float, float]:
        """The least and the largest speed ratio over a turn (sampled finely)."""
        r, _ = self.ratio(2.0 * math.pi * np.arange(n) / n)
        return float(np.min(r)), float(np.max(r))

    # ---- every law ----
    def duration(self, speed: float) -> float:
        """The span the law's check covers: one turn (constant, servo) or the ramp."""
        if self.kind in ("start_up", "braking"):
            return self.ramp_time
        if self.kind == "servo":
            return 2.0 * math.pi * self._inverse_series()[0] / abs(speed)
        return 2.0 * math.pi / abs(speed)

    def at_times(self, angle0: float, speed: float, t: R) -> tuple[R, R, R]:
        """theta, omega, alpha at times t."""
        t = np.asarray(t, dtype=float)
        w = speed
        if self.kind == "constant_speed":
            return angle0 + w * t, np.full_like(t, w), np.zeros_like(t)
        if self.kind in ("start_up", "braking"):
            tr = self.ramp_time
            s = np.clip(t, 0.0, tr)
            ph = math.pi * s / tr
            inside = (t > 0.0) & (t < tr)
            if self.kind == "start_up":
                th = angle0 + 0.5 * w * (s - tr / math.pi * np.sin(ph)) + w * np.maximum(t - tr, 0)
                om = 0.5 * w * (1.0 - np.cos(ph))
                al = np.where(inside, 0.5 * w * math.pi / tr * np.sin(ph), 0.0)
            else:
                th = angle0 + 0.5 * w * (s + tr / math.pi * np.sin(ph)) + w * np.minimum(t, 0)
                om = 0.5 * w * (1.0 + np.cos(ph))
                al = np.where(inside, -0.5 * w * math.pi / tr * np.sin(ph), 0.0)
            return th, om, al
        # servo: invert t = R(x) / w by Newton (dR/dx = 1/r > 0)
        x = w * t
        for _ in range(NEWTON_ITERATIONS):
            r, _ = self.ratio(x)
            step = (self.travel_integral(x) - w * t) * r
            x = x - step
            if float(np.max(np.abs(step), initial=0.0)) < 1e-15 * (1.0 + abs(w) * np.max(t)):
                break
        _, th, om, al = self.at_angles(angle0, speed, angle0 + x)
        return th, om, al

    def at_angles(self, angle0: float, speed: float, theta: R) -> tuple[R, R, R, R]:
        """Servo (and constant speed): t, theta, omega, alpha at crank angles theta
        (the turn that starts at angle0)."""
        theta = np.asarray(theta, dtype=float)
        x = theta - angle0
        if self.kind == "constant_speed":
            return x / speed, theta, np.full_like(x, speed), np.zeros_like(x)
        if self.kind != "servo":
            raise ValueError(f"a {self.kind} law is a function of time, not of the angle")
        r, dr = self.ratio(x)
        return self.travel_integral(x) / speed, theta, speed * r, speed * speed * r * dr

    def samples(self, angle0: float, speed: float, n: int) -> tuple[R, R, R, R]:
        """The law's check samples: (t, theta, omega, alpha), n of them, over its span:
        evenly spaced crank angles over a turn (constant, servo), evenly spaced times over
        the ramp (start_up, braking; endpoint excluded)."""
        if self.kind in ("constant_speed", "servo"):
            theta = angle0 + math.copysign(2.0 * math.pi, speed) * np.arange(n) / n
            return self.at_angles(angle0, speed, theta)
        t = np.linspace(0.0, self.ramp_time, n, endpoint=False)
        th, om, al = self.at_times(angle0, speed, t)
        return t, th, om, al

    def describe(self, speed: float) -> str:
        if self.kind == "constant_speed":
            return f"constant speed {speed:.6g} rad/s"
        if self.kind == "servo":
            lo, hi = self.ratio_range()
            return (
                f"servo law: speed {speed:.6g} rad/s times a periodic ratio of the crank angle "
                f"({lo:.4g} to {hi:.4g})"
            )
        what = "start-up from rest to" if self.kind == "start_up" else "braking to rest from"
        return f"{what} {speed:.6g} rad/s in {self.ramp_time:.6g} s (half-cosine ramp)"

    def record(self) -> dict[str, Any]:
        """The law as design.json records it (the numbers as exact doubles)."""
        out: dict[str, Any] = {"kind": self.kind}
        if self.kind == "servo":
            out["a0"] = self.a0
            out["harmonics"] = [{"order": k, "cos": a, "sin": b} for k, a, b in self.harmonics]
            if self.table:
                out["table"] = list(self.table)
        if self.kind in ("start_up", "braking"):
            out["ramp_time"] = self.ramp_time
        return out


def from_harmonics(items: tuple[tuple[int, float, float], ...]) -> DriveLaw:
    """r(x) = 1 + sum A_k cos(k x + phi_k), items (order, amplitude, phase)."""
    acc: dict[int, tuple[float, float]] = {}
    for k, amp, ph in items:
        a, b = acc.get(k, (0.0, 0.0))
        acc[k] = (a + amp * math.cos(ph), b - amp * math.sin(ph))
    return DriveLaw("servo", 1.0, tuple((k, a, b) for k, (a, b) in sorted(acc.items())))


def from_table(ratios: tuple[float, ...]) -> DriveLaw:
    """The trigonometric interpolant of speed ratios at crank angles 2 pi j / N."""
    n = len(ratios)
    f = np.fft.rfft(np.asarray(ratios, dtype=float)) / n
    harmonics = []
    for k in range(1, n // 2 + 1):
        if 2 * k == n:  # the Nyquist term of an even table: cosine only, half weight
            a, b = float(f[k].real), 0.0
        else:
            a, b = float(2.0 * f[k].real), float(-2.0 * f[k].imag)
        if a != 0.0 or b != 0.0:
            harmonics.append((k, a, b))
    return DriveLaw("servo", float(f[0].real), tuple(harmonics), table=tuple(ratios))


CONSTANT = DriveLaw()
