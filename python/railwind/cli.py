"""The ``railwind`` command line. Each subcommand parses its options, calls the Python API and
prints or writes what it returns; no physics here.

    railwind wind [--U 25 --V 60 --z 20 --L 25] [--form cospectrum] [--out DIR]
    railwind contact [--wheel s1002|lma|FILE] [--rail uic60|60n|FILE] [--out DIR]
    railwind run [CONFIG] [--out DIR] [--seed N] [--set key=value ...]
    railwind study NAME [--seeds N] [--workers N] [--scheduler ADDR] [--out DIR]
    railwind config [PATH]
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.console import Console
from rich.table import Table

from railwind.errors import RailwindError

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    help="Rail vehicles on bridges in turbulent crosswind.",
)
console = Console()


@app.callback()
def _root() -> None:
    """railwind: wind fields, wheel-rail contact and vehicle-bridge dynamics."""


def _writable(out: Path) -> Path:
    """Creates ``out`` and checks it can be written, before any computation."""
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".railwind-write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as error:
        raise typer.BadParameter(
            f"cannot write to {out}: {error.strerror}", param_hint="--out"
        ) from None
    return out


@app.command()
def wind(
    U: Annotated[float, typer.Option("--U", help="mean wind speed at z, m/s")] = 25.0,
    V: Annotated[float, typer.Option("--V", help="vehicle speed, m/s")] = 60.0,
    z: Annotated[
        float, typer.Option("--z", help="height of the car-body centre above ground, m")
    ] = 20.0,
    L: Annotated[float, typer.Option("--L", help="car length for the SCFs, m")] = 25.0,
    terrain: Annotated[str, typer.Option(help="terrain category A-D (JTG/T 3360-01-2018)")] = "B",
    C: Annotated[float, typer.Option("--C", help="Davenport decay constant of u and w")] = 7.0,
    form: Annotated[
        str,
        typer.Option(
            help="SCF form of the force spectra: cospectrum (Re S_AB/S_M), magnitude "
            "(|S_AB|/S_M), exponential, polynomial (fitted to the co-spectrum J²) or ground"
        ),
    ] = "cospectrum",
    out: Annotated[Path, typer.Option(help="output folder")] = Path("railwind-out/wind"),
) -> None:
    """Wind analysis of one case: running-vehicle spectra, coherence, SCFs and force spectra.

    Prints a table, writes ``wind.csv``, ``summary.json`` and the figures ``scf.png`` (like the
    paper's Fig. 6), ``spectra.png`` and ``coherence.png``.
    """
    from railwind import plotting
    from railwind.wind.coherence import check_form
    from railwind.wind.report import TABLE_FREQUENCIES, WindCase, analyse
    from railwind.wind.scf import SCF_FORMS

    try:
        check_form(form, SCF_FORMS)
    except RailwindError as error:
        console.print(f"[red]error:[/red] --form: {error}", soft_wrap=True)
        raise typer.Exit(2) from None
    out = _writable(out)
    try:
        case = WindCase(U=U, V=V, z=z, L=L, terrain=terrain, C=C, form=form)
        report = analyse(case)
        table = analyse(case, np.array(TABLE_FREQUENCIES))
    except RailwindError as error:
        console.print(f"[red]error:[/red] {error}")
        raise typer.Exit(2) from None
    _print_wind_table(table)
    report.write_csv(out / "wind.csv")
    summary = {"case": case.__dict__, **report.scalars}
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    for name, draw in (
        ("scf", plotting.scf_figure),
        ("spectra", plotting.spectra_figure),
        ("coherence", plotting.coherence_figure),
    ):
        draw(report, out / f"{name}.png")
    console.print(f"wrote wind.csv, summary.json, scf.png, spectra.png, coherence.png to {out}")


def _print_wind_table(report) -> None:
    from railwind.wind.report import COMPARED_SCFS

    c, case = report.columns, report.case
    s = report.scalars
    title = (
        f"U = {case.U:g} m/s at z = {case.z:g} m, terrain {case.terrain}, V = {case.V:g} m/s "
        f"(Vr = {s['V_r']:.3g}), L = {case.L:g} m, u* = {s['u_star']:.3f} m/s"
    )
    table = Table(title=title)
    columns = [
        ("n", "n Hz"),
        ("S_u", "S_u"),
        ("S_uM", "S_uM"),
        ("S_w", "S_w"),
        ("S_wM", "S_wM"),
        ("J_u2", f"J_u² {case.form}"),
        ("J_w2", f"J_w² {case.form}"),
    ]
    columns += [(f"J_u2_{form}", f"J_u² {form}") for form in COMPARED_SCFS if form != case.form]
    for _, label in columns:
        table.add_column(label, justify="right")
    for i in range(c["n"].size):
        table.add_row(*(f"{c[key][i]:.4g}" for key, _ in columns))
    console.print(table)
    console.print(
        f"α0 fitted to the co-spectrum J²: u {s['alpha0_u']:.3f}, w {s['alpha0_w']:.3f}; "
        f"to the magnitude coherence: u {s['alpha0_u_magnitude']:.3f}, "
        f"w {s['alpha0_w_magnitude']:.3f}; spectra in m²/s³"
    )


@app.command()
def run(
    path: Annotated[
        Path | None, typer.Argument(help="scenario file (TOML); default: the paper's base case")
    ] = None,
    out: Annotated[Path, typer.Option(help="output folder")] = Path("railwind-out/run"),
    seed: Annotated[int | None, typer.Option(help="seed of every random stream")] = None,
    set_: Annotated[
        list[str] | None,
        typer.Option("--set", help="override a scenario value, e.g. --set wind.U=30"),
    ] = None,
) -> None:
    """One crossing of the car over the bridge in turbulent crosswind.

    Prints the summary and writes summary.json, timeseries.h5, scenario.toml and figures.
    """
    from railwind.scenario import Scenario, parse_assignment
    from railwind.simulation import simulate

    out = _writable(out)
    try:
        scenario = Scenario.default() if path is None else Scenario.from_toml(path)
        scenario = scenario.with_values(dict(parse_assignment(a) for a in set_ or []))
        with console.status("simulating…") as status:
            result = simulate(scenario, seed=seed, progress=lambda m: status.update(m))
    except RailwindError as error:
        console.print(f"[red]error:[/red] {error}")
        raise typer.Exit(2) from None
    result.save(out)
    _print_summary(result.summary)
    console.print(f"wrote summary.json, timeseries.h5, scenario.toml and figures to {out}")
    if result.status != "completed":
        raise typer.Exit(3)


def _print_summary(summary: dict) -> None:
    table = Table(title=f"status: {summary['status']} {summary['detail']}".strip())
    table.add_column("index")
    table.add_column("value", justify="right")
    for section in ("vehicle", "bridge", "equilibrium", "timing"):
        for key, value in summary[section].items():
            text = "–" if value is None else f"{value:.4g}"
            table.add_row(f"{section}.{key}", text)
    train = summary.get("train")
    if train:
        # the train-wide maxima, with the car (0 = leading) where each occurs
        for key, value in train["max"].items():
            text = "–" if value is None else f"{value:.4g} (car {train['worst_car'][key]})"
            table.add_row(f"train.max.{key}", text)
    console.print(table)


@app.command()
def study(
    name: Annotated[str, typer.Argument(help="discretization, vehicle-speed or wind-speed")],
    config_path: Annotated[
        Path | None, typer.Option("--config", help="base scenario (TOML); default: base case")
    ] = None,
    seeds: Annotated[int, typer.Option(help="seeds per case (mean and spread)")] = 1,
    workers: Annotated[int, typer.Option(help="local worker processes")] = 1,
    scheduler: Annotated[
        str | None, typer.Option(help="Dask scheduler address, e.g. tcp://host:8786")
    ] = None,
    out: Annotated[Path | None, typer.Option(help="output folder")] = None,
    set_: Annotated[
        list[str] | None, typer.Option("--set", help="override a base-scenario value")
    ] = None,
) -> None:
    """The paper's case matrices (physics §16), each case with and without SCFs.

    Writes cases/<case>.json as each case finishes (a rerun resumes), cases.csv (one row per
    run), summary.csv (mean, spread and 95 % Student-t interval over seeds, relative errors
    without vs with SCF), for the discretization study deviations.csv (each Δt_w against the
    finest), and the figures like the paper's Figs 7-8 or 10-13 as PNG. Runs that derailed,
    diverged or failed stay in cases.csv with their status and reason, are left out of the
    tables, are listed at the end, and make the command exit with 1.
    """
    from functools import partial

    from rich.progress import Progress

    from railwind.plotting import study_figures
    from railwind.scenario import Scenario, parse_assignment
    from railwind.study import (
        aggregate,
        case_matrix,
        deviations,
        fingerprint,
        run_cases,
        simulate_case,
        write_table,
    )

    out = _writable(out or Path("railwind-out") / name)
    try:
        base = Scenario.default() if config_path is None else Scenario.from_toml(config_path)
        base = base.with_values(dict(parse_assignment(a) for a in set_ or []))
        base = base.with_values({"output.figures": False})
        cases = case_matrix(name, seeds=seeds)
        base_dict = base.model_dump(mode="json")
        evaluate = partial(simulate_case, base_dict)
        with Progress(console=console) as bar:
            task = bar.add_task(f"{name}: {len(cases)} runs", total=len(cases))
            results = run_cases(
                cases,
                evaluate,
                out,
                workers=workers,
                scheduler=scheduler,
                progress=lambda r: bar.advance(task),
                fingerprint=fingerprint(base_dict),
            )
    except RailwindError as error:
        console.print(f"[red]error:[/red] {error}")
        raise typer.Exit(2) from None
    rows = [
        {"case": r.case.name, "status": r.status, "error": r.error, **r.summary} for r in results
    ]
    write_table(rows, out / "cases.csv")
    summary = aggregate(results)
    write_table(summary, out / "summary.csv")
    table_deviations = deviations(summary) if name == "discretization" else None
    if table_deviations is not None:
        write_table(table_deviations, out / "deviations.csv")
    figures = study_figures(name, summary, out, table_deviations) if summary else []
    failed = [r for r in results if r.status != "ok"]
    console.print(f"{len(results) - len(failed)} of {len(results)} runs ok; tables in {out}")
    console.print(f"figures: {', '.join(p.name for p in figures) or 'none'}")
    if failed:
        table = Table(title=f"{len(failed)} runs did not complete (left out of the tables)")
        for column in ("case", "status", "reason"):
            table.add_column(column)
        for r in failed:
            table.add_row(r.case.name, r.status, r.error)
        console.print(table)
        raise typer.Exit(1)


@app.command()
def config(
    path: Annotated[
        Path | None, typer.Argument(help="a scenario file to check and print in full")
    ] = None,
) -> None:
    """Prints the default scenario (or PATH completed with its defaults) as TOML."""
    from railwind.scenario import Scenario

    try:
        scenario = Scenario.default() if path is None else Scenario.from_toml(path)
    except RailwindError as error:
        console.print(f"[red]error:[/red] {error}")
        raise typer.Exit(2) from None
    typer.echo(scenario.to_toml(), nl=False)


@app.command()
def contact(
    wheel: Annotated[str, typer.Option(help="s1002, lma, or a profile file")] = "s1002",
    rail: Annotated[str, typer.Option(help="uic60, 60n, or a profile file")] = "uic60",
    gauge: Annotated[float, typer.Option(help="track gauge, m")] = 1.435,
    inclination: Annotated[float, typer.Option(help="rail inclination (tan)")] = 1 / 40,
    flange_back: Annotated[float, typer.Option(help="flange-back distance, m")] = 1.360,
    r0: Annotated[float, typer.Option(help="nominal rolling radius, m")] = 0.46,
    rolled: Annotated[bool, typer.Option(help="roll the wheelset until both wheels touch")] = True,
    out: Annotated[Path, typer.Option(help="output folder")] = Path("railwind-out/contact"),
) -> None:
    """Contact geometry of a wheel/rail pair: contact points, Δr, contact angle, conicity.

    Writes ``geometry.csv``, ``summary.json`` and ``geometry.png``.
    """
    from railwind.contact.report import run

    out = _writable(out)
    try:
        summary = run(
            wheel,
            rail,
            out,
            rolled=rolled,
            gauge=gauge,
            inclination=inclination,
            flange_back_distance=flange_back,
            r0=r0,
        )
    except RailwindError as error:
        console.print(f"[red]error:[/red] {error}")
        raise typer.Exit(2) from None
    for amplitude, value in summary["equivalent_conicity"].items():
        console.print(f"tan γe({amplitude}) = {value:.4f}")
    console.print(f"wrote geometry.csv, summary.json, geometry.png to {out}")


def main() -> None:
    """Entry point of the ``railwind`` script."""
    app()
