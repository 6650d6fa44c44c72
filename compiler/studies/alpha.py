"""The alpha study of an added Assur group: vectorised design functions of the free
angle alpha (counterweight masses and k^2 from the derivation, lambdified once), the
admissibility conditions (transmission-angle margin, realisable inertias, positive
counterweight masses), the admissible ranges with refined edges, the sweep of the peak
input torque and its golden-section optimum (Figs. 6-9 of Briot & Arakelian 2016)."""

from __future__ import annotations

import cmath
import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import sympy as sp

from compiler.ir.config import AddedLink, AssurGroupConfig, CounterweightRequest
from compiler.ir.mechanism import Counterweight, Mechanism
from compiler.ir.study import AlphaStudy
from compiler.kinematics import AssemblyFailure, drive, solve
from compiler.kinematics.four_bar import FourBar, as_complex, four_bar
from compiler.model.dynamics import input_torque
from compiler.passes.assur_geometry import GroupNames, insert_group
from compiler.passes.counterweight_mass import solve_masses, solve_order
from compiler.passes.force_system import moment_scale, solve_force
from compiler.symbolic.group_moment import moment_model
from compiler.symbolic.subs import floats as _floats

STUDY_GRID = 20001  # fine alpha grid for the admissible ranges (vectorised, cheap)


SINGULAR_MARGIN = 1e-6


EDGE_TOL = 1e-7  # rad: admissible-range edges are this close to the true edge, or closer


def _band(fb: FourBar, cfg: AssurGroupConfig, mech: Mechanism) -> tuple[tuple[float, float], ...]:
    """Alpha intervals (rad, in [0, 2 pi)) where the added group stays at least the
    spec's singularity margin away from its change point over the motion: RRR: C, P2, P3
    collinear; RRP: C-D perpendicular to the guide."""
    th = drive.cycle(mech, 3600)
    mo = solve(mech, th)
    phi = np.unwrap(mo[fb.rocker].angle) + cmath.phase(fb.u_cb)  # world angle of C->B
    lo, hi = float(phi.min()), float(phi.max())
    base = cmath.phase(fb.u_base)
    forbidden = base if cfg.kind == "RRR" else base + cfg.guide_angle + math.pi / 2
    margin = cfg.singularity_margin
    width = math.pi - (hi - lo) - 2 * margin
    if width <= 0:
        return ()
    out = []
    for k in (0, 1):
        a = (forbidden - lo + k * math.pi + margin) % (2 * math.pi)
        out.append((a, a + width))
    return tuple(sorted(out))


def _in_band(alpha: np.ndarray, band: tuple[tuple[float, float], ...]) -> np.ndarray:
    a = np.mod(alpha, 2 * np.pi)
    ok = np.zeros(a.shape, dtype=bool)
    for lo, hi in band:
        for shift in (0.0, 2 * np.pi, -2 * np.pi):
            ok |= (a + shift > lo + 1e-9) & (a + shift < hi - 1e-9)
    return ok


def bare_k_squared(link: AddedLink) -> float:
    """The realisability rule: a link spanning its joints has at least the squared radius
    of gyration of a uniform slender bar of its length about its centre, l^2/12 (a
    slider, length 0: no bound)."""
    return link.length**2 / 12.0


@dataclass
class Study:
    """Vectorised design functions of alpha for one spec (no sympy after construction)."""

    mech: Mechanism
    fb: FourBar
    cfg: AssurGroupConfig
    requests: tuple[CounterweightRequest, ...]
    names: GroupNames
    # alpha -> (counterweight masses, mass moments about the frame origins) per body
    solve_cw: Callable[[np.ndarray], tuple[dict[str, np.ndarray], dict[str, np.ndarray]]]
    ksq: dict[str, Callable[..., Any]]  # body -> k^2(alpha)
    band: tuple[tuple[float, float], ...]

    def masses(self, alpha: np.ndarray) -> dict[str, np.ndarray]:
        return self.solve_cw(alpha)[0]

    def k_squared(self, alpha: np.ndarray) -> dict[str, np.ndarray]:
        ms = self.masses(alpha)
        return {b: f(alpha, ms) for b, f in self.ksq.items()}

    def least_k_squared(self) -> dict[str, float]:
        """The least k^2 a real link of the group can have (the realisability rule)."""
        links = {self.cfg.link.name: self.cfg.link, self.cfg.other.name: self.cfg.other}
        return {b: bare_k_squared(links[b]) for b in self.ksq}

    def conditions(self, alpha: np.ndarray) -> dict[str, np.ndarray]:
        """Each admissibility condition at `alpha` (bool arrays), in the order they are
        reported: the transmission-angle margin, every k^2 realisable, every counterweight
        mass positive."""
        alpha = np.asarray(alpha, dtype=float)
        out = {"band": _in_band(alpha, self.band)}
        masses, _ = self.solve_cw(alpha)
        least = self.least_k_squared()
        for b, f in self.ksq.items():
            out[f"k2:{b}"] = f(alpha, masses) >= least[b]
        for b, v in masses.items():
            out[f"mass:{b}"] = v > 0
        return out

    def admissible(self, alpha: np.ndarray) -> np.ndarray:
        ok = np.ones(np.shape(alpha), dtype=bool)
        for v in self.conditions(alpha).values():
            ok &= v
        return ok

    def design(self, alpha: float) -> Mechanism:
        """The balanced six-bar at `alpha` (counterweights and inertias from the closed forms)."""
        a = np.array([alpha])
        ks = {b: float(v[0]) for b, v in self.k_squared(a).items()}
        masses, moments = self.solve_cw(a)
        ms = {b: float(v[0]) for b, v in masses.items()}
        bodies = {self.cfg.link.name: self.cfg.link, self.cfg.other.name: self.cfg.other}
        inertia = {b: bodies[b].mass * ks[b] for b in ks}
        six, _ = insert_group(self.mech, self.fb, self.cfg, alpha, inertia)
        cws = []
        for r in self.requests:
            wv = complex(moments[r.body][0])
            if abs(wv) <= 1e-12 * moment_scale(self.mech):  # relative: scale invariance
                continue
            radius = abs(wv) / ms[r.body]
            d = wv / abs(wv)
            cws.append(
                Counterweight(
                    f"{r.body}__cw",
                    r.body,
                    (radius * d.real, radius * d.imag),
                    ms[r.body],
                    ms[r.body] * r.radius_of_gyration**2,
                    radius,
                )
            )
        return six.with_counterweights(tuple(cws), f"{self.mech.name}_balanced")

    def peak_torque(self, alpha: float, samples: int) -> float:
        m = self.design(alpha)
        th = drive.cycle(m, samples)
        try:
            mo = solve(m, th)
        except AssemblyFailure:
            return math.nan
        if any(c.min() < SINGULAR_MARGIN for c in mo.conditioning.values()):
            return math.nan
        # the group's transmission angle, measured on the six-bar's motion (the band is
        # its closed form; this guards the equivalence)
        least = math.sin(self.cfg.singularity_margin) * (1 - 1e-6)
        if mo.conditioning[self.names.joint_middle].min() < least:
            return math.nan
        return float(np.max(np.abs(input_torque(m, mo))))


def _lambdify(args: Any, expr: sp.Expr) -> Callable[..., Any]:
    """A numpy function of `expr`: the NumPy printer with `numpy` as its only name (the
    string "numpy" would run `from numpy import *`, importing numpy's test, f2py, random
    and polynomial packages: a fifth of a fresh Assur compile's work)."""
    from sympy.printing.numpy import NumPyPrinter

    return sp.lambdify(args, expr, modules=[{"numpy": np}], printer=NumPyPrinter())


def build_study(
    mech: Mechanism, cfg: AssurGroupConfig, requests: tuple[CounterweightRequest, ...]
) -> Study:
    fb = four_bar(mech, cfg.attach_to)
    band = _band(fb, cfg, mech)
    probe_alpha = (band[0][0] + band[0][1]) / 2 if band else math.pi / 2
    six, names = insert_group(mech, fb, cfg, probe_alpha)
    xs, ys = f"x_{names.attach_point}_{fb.rocker}", f"y_{names.attach_point}_{fb.rocker}"
    fs = solve_force(six, requests, frozenset({xs, ys}))
    arm = cfg.other.length if cfg.kind == "RRR" else cfg.link.length
    sx, sy_ = fs.sy.info[xs].symbol, fs.sy.info[ys].symbol
    cw_syms = [fs.cw_mass[r.body] for r in requests]
    fixed = {k: v for k, v in fs.values.items() if k not in (sx, sy_, *cw_syms)}
    raw = {}
    for r in requests:
        wx, wy = fs.unknowns[r.body]
        expr = (fs.sol[wx] + sp.I * fs.sol[wy]).xreplace(_floats(fixed))
        raw[r.body] = _lambdify((sx, sy_, *cw_syms), expr)
    order = [r.body for r in requests]
    order = solve_order(
        {
            b: {
                c.body
                for c in requests
                if fs.cw_mass[c.body]
                in (fs.sol[fs.unknowns[b][0]] + fs.sol[fs.unknowns[b][1]]).free_symbols
            }
            for b in order
        }
    )
    pivot = {r.body: as_complex(six.body(r.body).point(fs.model.pivot[r.body])) for r in requests}

    def solve_cw(alpha: np.ndarray) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
        """Counterweight masses and mass moments about the frame origins at `alpha`."""
        alpha = np.asarray(alpha, dtype=float)
        p = fb.p_c + arm * fb.u_cb * np.exp(1j * alpha)

        def v_of(body: str, known: dict[str, np.ndarray]) -> np.ndarray:
            args = [known.get(c.body, np.zeros(np.shape(alpha))) for c in requests]
            return np.asarray(raw[body](p.real, p.imag, *args)) + 0j

        return solve_masses(
            order,
            v_of,
            pivot,
            {r.body: r.radius for r in requests},
            {r.body: r.mass for r in requests},
            np.shape(alpha),
        )

    ksq_fn = _ksq_functions(six, fb, cfg, fs, requests)
    return Study(mech, fb, cfg, requests, names, solve_cw, ksq_fn, band)


def _ksq_functions(
    six: Mechanism,
    fb: FourBar,
    cfg: AssurGroupConfig,
    fs: Any,
    requests: tuple[CounterweightRequest, ...],
) -> dict[str, Callable[..., Any]]:
    """Each added link's k^2 as a numpy function of alpha and the counterweight masses:
    the moment model of a probe design, its counterweights' inertias scaled with their
    masses."""
    cw_probe = _probe_cws(six, fs, requests)
    probe = replace(
        six,
        bodies=tuple(
            replace(b, counterweights=tuple(c for c in cw_probe if c.body == b.name))
            for b in six.bodies
        ),
    )
    mm = moment_model(probe, fb, cfg, check=False)
    ksq_fn: dict[str, Callable[..., Any]] = {}
    cw_mass_names = {f"mcw_{r.body}": r.body for r in requests}
    # a counterweight's inertia scales with its mass (its radius of gyration is given)
    scaled = {
        mm.symbols[f"Icw_{c.body}"].symbol: mm.symbols[f"mcw_{c.body}"].symbol
        * (c.inertia / c.mass)
        for c in cw_probe
        if f"Icw_{c.body}" in mm.symbols
    }
    for body, expr in mm.k_squared.items():
        expr = expr.xreplace(scaled)
        free = sorted(expr.free_symbols, key=lambda s: s.name)
        dyn = [s for s in free if s.name in cw_mass_names]
        consts = {s: float(mm.symbols[s.name].value or 0.0) for s in free if s not in dyn}
        f = _lambdify(dyn, expr.xreplace(_floats(consts)))

        def k_of(
            alpha: np.ndarray, masses: dict[str, np.ndarray], f: Any = f, dyn: list[sp.Symbol] = dyn
        ) -> np.ndarray:
            v = f(*[masses[cw_mass_names[s.name]] for s in dyn])
            return np.broadcast_to(np.asarray(v, dtype=float), np.shape(alpha)).copy()

        ksq_fn[body] = k_of
    return ksq_fn


def _probe_cws(
    six: Mechanism, fs: Any, requests: tuple[CounterweightRequest, ...]
) -> list[Counterweight]:
    """Counterweights of the probe design, each at its radius from its body's pivot."""
    out = []
    for r in requests:
        w = fs.numeric[r.body]
        mass = fs.values[fs.cw_mass[r.body]]
        if mass <= 0:
            continue
        radius = abs(w) / mass
        px, py = six.body(r.body).point(fs.model.pivot[r.body])
        out.append(
            Counterweight(
                f"{r.body}__cw",
                r.body,
                (px + radius, py),
                mass,
                mass * r.radius_of_gyration**2,
                radius,
            )
        )
    return out


def _intervals(alpha: np.ndarray, ok: np.ndarray) -> list[tuple[int, int]]:
    runs, start = [], None
    for i, v in enumerate(ok):
        if v and start is None:
            start = i
        if not v and start is not None:
            runs.append((start, i - 1))
            start = None
    if start is not None:
        runs.append((start, len(ok) - 1))
    return runs


@dataclass(frozen=True)
class Sweep:
    alpha: np.ndarray
    geometric: np.ndarray
    admissible: np.ndarray
    k_squared: dict[str, np.ndarray]
    masses: dict[str, np.ndarray]
    peak_torque: np.ndarray


def run_study(
    study: Study,
    samples: int,
    points: int | None = None,
    progress: Callable[[int], None] | None = None,
) -> Sweep:
    """Sweep `points` alpha values over [0, 2 pi): admissibility and peak input torque."""
    n = points or study.cfg.sweep_points
    alpha = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    geometric = _in_band(alpha, study.band)
    ks = study.k_squared(alpha)
    ms = study.masses(alpha)
    admissible = study.admissible(alpha)
    torque = np.full(n, np.nan)
    for i in range(n):
        if admissible[i]:
            torque[i] = study.peak_torque(float(alpha[i]), samples)
            if not math.isfinite(torque[i]):
                admissible[i] = False
        if progress is not None:
            progress(1)
    return Sweep(alpha, geometric, admissible, ks, ms, torque)


def admissible_ranges(study: Study) -> tuple[tuple[float, float], ...]:
    """Admissible alpha intervals (rad): the grid's runs, each edge refined on a sub-grid
    between the last inadmissible and the first admissible value, so that both ends are
    admissible (within EDGE_TOL of the true edge). An interval through 0 is returned as
    (lo, hi) with hi > 2 pi."""
    alpha = np.linspace(0.0, 2 * np.pi, STUDY_GRID)
    ok = study.admissible(alpha)
    runs = []
    for i, j in _intervals(alpha, ok):
        lo = _edge(study, float(alpha[i - 1]), float(alpha[i])) if i > 0 else float(alpha[i])
        last = len(alpha) - 1
        hi = _edge(study, float(alpha[j + 1]), float(alpha[j])) if j < last else float(alpha[j])
        runs.append((lo, hi))
    if len(runs) > 1 and ok[0] and ok[-1]:
        first, last_run = runs[0], runs[-1]
        runs = [*runs[1:-1], (last_run[0], first[1] + 2 * np.pi)]
    return tuple(sorted(runs))


def _edge(study: Study, bad: float, good: float) -> float:
    """The admissible value nearest the edge between `bad` and `good` (one sub-grid)."""
    n = int(math.ceil(abs(good - bad) / EDGE_TOL)) + 1
    sub = np.linspace(good, bad, n)
    ok = study.admissible(sub)
    k = int(np.argmin(ok)) if not ok.all() else n
    return float(sub[max(k - 1, 0)])


def _golden(f: Callable[[float], float], a: float, b: float, iters: int = 22) -> float:
    """Minimum of a unimodal f on [a, b]: 22 golden steps shrink a 4 deg bracket below
    0.001 deg, finer than the 0.01 deg the optimum is rounded to."""
    g = (math.sqrt(5) - 1) / 2
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = f(c), f(d)
    for _ in range(iters):
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = f(d)
    return (a + b) / 2


def refine_optimum(study: Study, sw: Sweep, samples: int) -> float | None:
    """Alpha of lowest peak input torque: the best grid value of the sweep, refined by a
    golden-section search between its neighbours (inadmissible alpha counts as +inf),
    rounded to 0.01 deg."""
    alpha, admissible, torque = sw.alpha, sw.admissible, sw.peak_torque
    if not admissible.any():
        return None
    i = int(np.nanargmin(np.where(admissible, torque, np.nan)))
    lo = float(alpha[i - 1]) if i > 0 else float(alpha[i]) - (alpha[1] - alpha[0])
    hi = float(alpha[i + 1]) if i + 1 < len(alpha) else float(alpha[i]) + (alpha[1] - alpha[0])

    def f(a: float) -> float:
        if not _admissible_at(study, a):
            return math.inf
        v = study.peak_torque(a, samples)
        return v if math.isfinite(v) else math.inf

    optimum = _golden(f, lo, hi)
    # A designer builds alpha to a hundredth of a degree; rounding also keeps the
    # emitted design free of the search's last digits.
    rounded = math.radians(round(math.degrees(optimum), 2))
    if math.isfinite(f(rounded)):
        optimum = rounded
    if not math.isfinite(f(optimum)) or f(optimum) > torque[i]:
        optimum = float(alpha[i])
    return optimum % (2 * math.pi)


def alpha_study(
    study: Study,
    samples: int,
    progress: Callable[[int], None] | None = None,
    sweep: bool = True,
) -> AlphaStudy:
    """The admissible ranges, and with `sweep` the peak input torque over the sweep's
    alpha values and its refined optimum (without: no alpha values, no optimum; a fixed
    alpha needs neither)."""
    cfg = study.cfg
    ranges = admissible_ranges(study)
    if sweep:
        sw = run_study(study, samples, progress=progress)
        optimum = refine_optimum(study, sw, samples)
    else:
        none = np.zeros(0)
        sw = Sweep(none, none.astype(bool), none.astype(bool), {}, {}, none)
        optimum = None
    chosen = cfg.alpha if cfg.alpha is not None else optimum
    if chosen is None:
        chosen = math.nan
    return AlphaStudy(
        cfg.kind,
        sw.alpha,
        sw.geometric,
        sw.admissible,
        sw.k_squared,
        sw.masses,
        sw.peak_torque,
        ranges,
        study.band,
        float(chosen),
        optimum,
    )


def _admissible_at(study: Study, alpha: float) -> bool:
    return bool(study.admissible(np.array([alpha]))[0])
