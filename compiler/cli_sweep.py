"""`balance sweep SPEC alpha`: the free angle of an added Assur group swept over a turn
(compiler/sweep.py, the figures compiler/sweep_plot.py), registered on the app by
compiler.cli."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from compiler.cli_common import EXIT_BAD_INPUT, JsonOpt, SpecArg, _guard, _p
from compiler.cli_output import error, progress, sweep_document


def sweep(
    spec: SpecArg,
    parameter: Annotated[
        str, typer.Argument(help="The free parameter: alpha.", metavar="PARAMETER")
    ],
    out: Annotated[
        Path | None,
        typer.Option(
            "-o",
            "--out",
            metavar="DIR",
            help="Where CSV and plots go (default build/sweep/<name>/).",
        ),
    ] = None,
    points: Annotated[
        int | None,
        typer.Option(
            metavar="N", help="Alpha values over a full turn (default: the spec's sweep_points)."
        ),
    ] = None,
    as_json: JsonOpt = False,
) -> None:
    """Sweep the free angle alpha of an added Assur group: admissible range, radii of
    gyration, counterweight mass and peak input torque (the paper's Figs. 6-9)."""
    import time

    from compiler.output import check_replaceable, claim_directory, finish_claim
    from compiler.spec.loader import load_spec
    from compiler.sweep import paper_values, plot, study_for, to_csv
    from compiler.sweep import sweep as run_sweep

    if parameter != "alpha":
        error(f"cannot sweep {parameter!r}: the sweepable parameter is alpha")
        raise typer.Exit(EXIT_BAD_INPUT)
    _check_points(points)
    from compiler.documents import require_mechanism

    _guard(lambda: require_mechanism(str(spec), "sweep"))
    loaded_any = _guard(lambda: load_spec(str(spec)))
    from compiler.ir.config import LoadedSpec

    if not isinstance(loaded_any, LoadedSpec):
        typer.echo(f"error: {_p(spec)}: a serial arm has no free angle alpha to sweep", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    loaded = loaded_any
    out_dir = out or Path("build") / "sweep" / loaded.name
    _guard(
        lambda: check_replaceable(out_dir, results=True)
    )  # before the work, again before writing
    study = _guard(lambda: study_for(loaded))
    points = points or study.cfg.sweep_points
    t0 = time.perf_counter()
    with progress("alpha sweep", points + 1) as bar:
        sw, summary = _guard(
            lambda: run_sweep(study, loaded.verify.samples, points, lambda n: bar.step(n=n))
        )
        elapsed = time.perf_counter() - t0
        bar.show("plotting")
        _guard(lambda: claim_directory(out_dir, "balance sweep"))
        try:
            csv_path = out_dir / f"{loaded.name}_alpha_sweep.csv"
            _guard(lambda: csv_path.write_text(to_csv(study, sw), encoding="utf-8"))
            figures = _guard(lambda: plot(study, sw, summary, out_dir, loaded))
        finally:
            finish_claim(out_dir, "balance sweep")
        bar.step("plotted")
    if as_json:
        typer.echo(
            sweep_document(
                spec, loaded, points, elapsed, summary, paper_values(loaded), (csv_path, *figures)
            )
        )
        return
    _print_sweep(
        points, loaded.verify.samples, elapsed, summary, paper_values(loaded), (csv_path, *figures)
    )


def _print_sweep(
    points: int,
    samples: int,
    elapsed: float,
    summary: Any,
    paper: tuple[float | None, float | None],
    files: tuple[Path, ...],
) -> None:
    """The sweep's results in words, with the paper's values where the spec cites them."""
    paper_alpha, paper_ratio = paper
    typer.echo(
        f"swept {points} alpha values x {samples} crank positions and refined "
        f"the optimum in {elapsed:.3f} s"
    )
    typer.echo(f"admissible alpha: {summary.ranges}")
    typer.echo(
        f"optimum alpha: {summary.optimum_deg:.2f} deg, peak input torque "
        f"{summary.optimum_torque:.6g} N m"
        + (f" (paper: {paper_alpha:.0f} deg)" if paper_alpha is not None else "")
    )
    typer.echo(
        f"worst admissible alpha: {summary.worst_deg:.2f} deg, peak input torque "
        f"{summary.worst_torque:.6g} N m"
    )
    typer.echo(
        f"reduction worst/optimum: {summary.ratio:.3g}x"
        + (f" (paper: {paper_ratio:.3g}x)" if paper_ratio is not None else "")
    )
    for p in files:
        typer.echo(f"wrote {p}")


def _check_points(points: int | None) -> None:
    """--points: 3 to SWEEP_POINTS_MAX alpha values, as the spec's sweep_points (exit 2)."""
    from compiler.spec.balance_model import SWEEP_POINTS_MAX

    if points is not None and not 3 <= points <= SWEEP_POINTS_MAX:
        error(
            f"--points: 3 to {SWEEP_POINTS_MAX} alpha values (as the spec's sweep_points), "
            f"got {points}"
        )
        raise typer.Exit(EXIT_BAD_INPUT)
