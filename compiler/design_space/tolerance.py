"""`balance tolerance`: how much shaking a built design keeps once manufactured.

Model. Every manufacturing parameter of the built design (compiler/design_space/batched.py:
joint point coordinates, masses, counterweight positions) is off by an independent
uniform error within its tolerance (+-0.05 mm, +-1 %, +-0.1 mm by default). The design is
not re-synthesised: the counterweights are the built ones.

Monte Carlo. Samples are drawn per chunk of samples from
`numpy.random.default_rng([seed, chunk])`, so the results do not depend on how chunks are
spread over workers. (Antithetic pairs would be wasted here: for a balanced design the
response is nearly linear, and delta and -delta have the same peak.) Each copy's shaking
force and moment are evaluated exactly along its own motion, all copies of a chunk at once.

First order. The sensitivities J_k(t) = d f(t) / d p_k come from central differences with
step the tolerance itself (all 2P copies in one batch; their error is third order in the
tolerance). The first-order estimate of a sample is f0(t) + J(t) delta.

Stated error of the first-order estimate, from derivatives, before any sample is drawn:
for any errors within the tolerances, |f(delta) - f0 - J delta| <= 1/2 sum_kl |H_kl| h_k h_l
+ O(h^3) (the Taylor remainder of second order, each |delta_k| <= h_k), with the second
derivatives H_kl(t) from differences of copies perturbed by one and two tolerance steps
(P + P(P-1)/2 copies, one batch). So the stated error is
e = max_t 1/2 sum_kl |H_kl(t)| h_k h_l: the first-order peak of every sample is within e of
its exact peak (|max|a| - max|b|| <= max|a - b|, here a - b is that remainder), and so is
every percentile (a percentile moves no more than the largest per-sample change). The
report gives e, the differences actually seen, and whether every one is within it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compiler.design_space.batched import Item, copies, items, shaking
from compiler.design_space.model import Tolerance
from compiler.errors import DesignError

Array = NDArray[Any]
CHUNK = 500  # samples per task
PERCENTILES = (50.0, 95.0, 99.0)


@dataclass(frozen=True)
class Setup:
    mech: Any  # the built (balanced) Mechanism
    items: list[Item]
    theta: Array
    f0: Array  # nominal shaking force (complex), shape (n,)
    m0: Array  # nominal shaking moment
    jf: Array  # (P, n) d force / d p_k
    jm: Array  # (P, n) d moment / d p_k
    force_ref: float  # the original's peak shaking force
    moment_ref: float  # the original's peak shaking moment
    force_bound: float  # the stated error of the first-order peak force (N)
    moment_bound: float  # the same, moment (N m)


def setup(result: Any, tol: Tolerance) -> Setup:
    from compiler.kinematics.drive import samples

    mech = result.balanced
    its = items(mech, tol.lengths, tol.masses, tol.counterweight_positions)
    _, q = samples(mech, result.spec.verify.samples)
    theta = q[:, 0] if q.shape[1] == 1 else q
    fo, mo = shaking(result.original, theta)
    f0, m0 = shaking(mech, theta)
    h = np.array([i.half_width for i in its])
    P = len(its)
    steps = np.concatenate([np.diag(h), -np.diag(h)])  # (2P, P)
    live = h > 0
    f, m = _assembled(mech, its, steps, theta)
    with np.errstate(invalid="ignore", divide="ignore"):
        jf = np.where(live[:, None], (f[:P] - f[P:]) / (2 * h[:, None]), 0.0)
        jm = np.where(live[:, None], (m[:P] - m[P:]) / (2 * h[:, None]), 0.0)
    fb, mb = _second_order_bounds(mech, its, theta, h, (f0, m0), (f, m))
    return Setup(
        mech,
        its,
        theta,
        f0,
        m0,
        jf,
        jm,
        float(np.max(np.abs(fo))),
        float(np.max(np.abs(mo))),
        fb,
        mb,
    )


def _assembled(mech: Any, its: list[Item], steps: Array, theta: Array) -> tuple[Array, Array]:
    """The copies `steps` (one or two tolerance steps off), which must all assemble."""
    f, m, ok, group = copies(mech, its, steps, theta)
    if not ok.all():
        row = steps[int(np.flatnonzero(~ok)[0])]
        off = ", ".join(its[k].label for k in np.flatnonzero(row))
        raise DesignError(
            [
                mech.diagnostic(
                    "mechanism",
                    f"the built design is at the limit of assembly for these tolerances: with "
                    f"{off} off by its tolerance the loop closed at joint {group} cannot "
                    "close; tighten the tolerances or move the design away from the limit "
                    "(the lengths of that loop)",
                )
            ]
        )
    return f, m


def _second_order_bounds(
    mech: Any,
    its: list[Item],
    theta: Array,
    h: Array,
    nominal: tuple[Array, Array],
    single: tuple[Array, Array],
) -> tuple[float, float]:
    """max_t 1/2 sum_kl |H_kl(t)| h_k h_l for force and moment: the diagonal from
    f(+h_k) + f(-h_k) - 2 f0, each pair k < l from f(h_k + h_l) - f(h_k) - f(h_l) + f0."""
    P = len(its)
    live = [k for k in range(P) if h[k] > 0]
    pairs = [(a, b) for i, a in enumerate(live) for b in live[i + 1 :]]
    steps = np.zeros((len(pairs), P))
    for r, (a, b) in enumerate(pairs):
        steps[r, a], steps[r, b] = h[a], h[b]
    out = []
    f2 = _assembled(mech, its, steps, theta) if pairs else (None, None)
    for q in (0, 1):
        n0, plus, minus = nominal[q], single[q][:P], single[q][P:]
        acc = np.abs(plus + minus - 2 * n0).sum(axis=0) / 2  # 1/2 |H_kk| h_k^2 summed
        if pairs:
            ia = np.array([a for a, _ in pairs])
            ib = np.array([b for _, b in pairs])
            mixed = f2[q] - plus[ia] - plus[ib] + n0  # H_kl h_k h_l
            acc = acc + np.abs(mixed).sum(axis=0)  # both (k, l) and (l, k), halved
        out.append(float(acc.max()))
    return out[0], out[1]


def chunk_deltas(s: Setup, seed: int, chunk: int, n: int) -> Array:
    """The `n` samples of chunk `chunk`, shape (n, P)."""
    h = np.array([i.half_width for i in s.items])
    return np.random.default_rng([seed, chunk]).uniform(-1.0, 1.0, (n, len(h))) * h


def evaluate_chunk(s: Setup, seed: int, chunk: int, n: int) -> dict[str, Array]:
    """Per sample: exact and first-order peaks of force (N) and moment (N m). Runs on a
    worker."""
    d = chunk_deltas(s, seed, chunk, n)
    f, m, _, _ = copies(s.mech, s.items, d, s.theta)  # NaN: the copy does not assemble
    fl = s.f0 + d @ s.jf
    ml = s.m0 + d @ s.jm
    return {
        "chunk": np.array([chunk]),
        "force": np.abs(f).max(axis=1),
        "moment": np.abs(m).max(axis=1),
        "force_linear": np.abs(fl).max(axis=1),
        "moment_linear": np.abs(ml).max(axis=1),
    }


def _shares(j: Array, s: Setup) -> list[tuple[str, float, float]]:
    """(item, share of the first-order variance, peak |J_k| x tolerance), largest first."""
    h = np.array([i.half_width for i in s.items])
    var = (np.abs(j) ** 2).sum(axis=1) * h**2 / 3.0  # uniform: variance h^2 / 3
    total = float(var.sum()) or 1.0
    peak = np.abs(j).max(axis=1) * h
    order = np.argsort(-var, kind="stable")
    return [(s.items[k].label, float(var[k] / total), float(peak[k])) for k in order]


def _by_kind(j: Array, s: Setup) -> dict[str, float]:
    h = np.array([i.half_width for i in s.items])
    var = (np.abs(j) ** 2).sum(axis=1) * h**2 / 3.0
    total = float(var.sum()) or 1.0
    out: dict[str, float] = {}
    for k, it in enumerate(s.items):
        out[it.kind] = out.get(it.kind, 0.0) + float(var[k] / total)
    return out


def _dist(x: Array, ref: float) -> dict[str, float]:
    r = x / ref
    p = np.percentile(r, PERCENTILES)
    return {"median": float(p[0]), "p95": float(p[1]), "p99": float(p[2]), "max": float(r.max())}


def report(
    s: Setup, tol: Tolerance, res: dict[str, Array], seconds: float, where: str
) -> dict[str, Any]:
    ok = np.isfinite(res["force"])
    if not ok.any():
        raise DesignError(
            [s.mech.diagnostic("mechanism", "no manufactured copy assembles along the motion")]
        )
    out: dict[str, Any] = {
        "samples": int(res["force"].shape[0]),
        # copies that do not close a loop somewhere along the motion: left out below
        "not_assembled": int((~ok).sum()),
        "seconds": seconds,
        "samples_per_second": res["force"].shape[0] / seconds if seconds > 0 else math.inf,
        "ran": where,
        "tolerances": {
            "lengths_m": tol.lengths,
            "masses_relative": tol.masses,
            "counterweight_positions_m": tol.counterweight_positions,
            "distribution": "uniform within +-tolerance, independent",
            "seed": tol.seed,
        },
        "parameters": len(s.items),
        "nominal": {
            "force_ratio": float(np.abs(s.f0).max() / s.force_ref),
            "moment_ratio": float(np.abs(s.m0).max() / s.moment_ref),
        },
        "original_peaks": {"force_N": s.force_ref, "moment_Nm": s.moment_ref},
    }
    for q, ref, j in (("force", s.force_ref, s.jf), ("moment", s.moment_ref, s.jm)):
        exact, lin = res[q][ok], res[f"{q}_linear"][ok]
        de, dl = _dist(exact, ref), _dist(lin, ref)
        diff = np.abs(exact - lin)
        bound = s.force_bound if q == "force" else s.moment_bound
        pct_diff = max(abs(de[k] - dl[k]) for k in ("median", "p95", "p99")) * ref
        shares = _shares(j, s)
        out[q] = {
            "residual_ratio": de,
            "first_order_ratio": dl,
            "largest_contributor": {"item": shares[0][0], "variance_share": shares[0][1]},
            "contributors": [
                {"item": n, "variance_share": v, "peak_per_tolerance_ratio": p / ref}
                for n, v, p in shares[:8]
            ],
            "by_kind": _by_kind(j, s),
            "cross_check": {
                "stated_error_ratio": bound / ref,
                "largest_sample_difference_ratio": float(diff.max() / ref),
                "samples_within_stated_error": int((diff <= bound).sum()),
                "samples_compared": int(ok.sum()),
                "largest_percentile_difference_ratio": pct_diff / ref,
                "holds": bool(pct_diff <= bound and (diff <= bound).all()),
            },
        }
    return out


def table(res: dict[str, Array]) -> str:
    cols = ["force", "moment", "force_linear", "moment_linear"]
    lines = ["sample," + ",".join(c + ("_N" if c.startswith("force") else "_Nm") for c in cols)]
    n = res["force"].shape[0]
    for i in range(n):
        lines.append(f"{i}," + ",".join(repr(float(res[c][i])) for c in cols))
    return "\n".join(lines) + "\n"
