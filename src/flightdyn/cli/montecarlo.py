"""``flightdyn montecarlo AIRCRAFT --dispersions FILE --runs N [--scenario FILE | --mission
dive] [--seed S] [--scheduler ADDR]``: a Monte Carlo study on a local Dask cluster, any cluster
or this process (docs/scale.md)."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from . import app
from ._common import (
    console,
    echo_json,
    output_folder,
    live_warnings,
    print_warnings,
    quantity,
    recorded_warnings,
    resumable,
)


@app.command()
def montecarlo(
    aircraft: str = typer.Argument(
        ...,
        help="Aircraft file (YAML) or bundled example whose fields the dispersions name (with --mission: the morphing vehicle, morphing-mav).",
    ),
    dispersions: Path = typer.Option(
        ...,
        "--dispersions",
        "-d",
        help="Dispersion file (YAML): dotted paths (mass.mass, aerodynamics.Cma, initial.trim.speed, wind.east) to {normal: {std, mean}} or {uniform: {low, high}}, with units or %; optional correlation:, outcomes:, events:.",
    ),
    runs: int = typer.Option(..., "--runs", "-n", help="Number of runs."),
    scenario: Optional[str] = typer.Option(
        None,
        "--scenario",
        "-s",
        help="Scenario file or bundled scenario the runs fly (its start, inputs, wind, stop criteria, controllers); default: 60 s level flight from the aircraft's default start.",
    ),
    mission: Optional[str] = typer.Option(
        None,
        "--mission",
        "-m",
        help="Instead of a scenario: a window mission of the morphing MAV (dive, turn or a mission file); the dispersions then name its environment (wind.east, wind.gust.amplitude, ...; the file's environment: key is the nominal wind section).",
    ),
    variant: Optional[str] = typer.Option(
        None,
        "--variant",
        help="With --mission: the schedule flown (fast, slow, continuous, swept, straight; default fast).",
    ),
    seed: int = typer.Option(0, "--seed", help="Seed of the random draws (the same seed gives the same study)."),
    scheduler: Optional[str] = typer.Option(
        None,
        "--scheduler",
        help="'local' (a Dask cluster over this machine's cores), 'serial' (this process) or a running Dask scheduler's address tcp://HOST:PORT; default: local, or serial for a study of one chunk.",
    ),
    workers: Optional[int] = typer.Option(
        None, "--workers", help="Worker processes of the local cluster (default: one per core)."
    ),
    duration: Optional[str] = typer.Option(None, "--duration", help="Run length [s] instead of the scenario's."),
    chunk: Optional[int] = typer.Option(
        None, "--chunk", help="Runs per task and per stored chunk (default: about a sixteenth of the study, 10 to 500)."
    ),
    json_out: bool = typer.Option(False, "--json", help="Print runs, seed, statistics and the output file as JSON."),
    plot: bool = typer.Option(
        False,
        "--plot",
        help="Also write histograms of the outcomes and scatter plots against the parameters (PNG) into --out.",
    ),
    out: Path = typer.Option(
        Path("out"),
        "--out",
        "-o",
        help="Folder for montecarlo.nc (a mission study: montecarlo_mission_NAME.nc; a second run into the same folder resumes) and the plots.",
    ),
):
    """Monte Carlo study: dispersed aircraft, start, wind and stop criteria, seeded runs in batches on a Dask cluster, statistics with confidence intervals.

    Each run flies the scenario with its own draw of the dispersed fields (the duration, step,
    inputs and controllers are shared).  The results, one row per run with the parameters as
    coordinates, go to OUT/montecarlo.nc as each chunk finishes: a worker that dies loses no
    finished chunk, and running the same command again resumes (or returns the finished
    study).  Statistics: probabilities of the stop reasons and of the file's events with
    Wilson intervals; means, standard deviations and 5/50/95 % quantiles of the outcomes with
    their 95 % intervals.
    """
    import os
    import sys

    from ..errors import InputError
    from ..montecarlo import mission_study, prepare_study, run_mission_montecarlo, run_montecarlo
    from ..distributed import check_scheduler

    check_scheduler(scheduler)
    if workers is not None and workers < 1:
        raise InputError(file="argument", field="--workers", value=workers, expected="1 or more worker processes")
    if chunk is not None and chunk < 1:
        raise InputError(file="argument", field="--chunk", value=chunk, expected="1 or more runs per chunk")
    if variant is not None and mission is None:
        raise InputError(
            file="argument",
            field="--variant",
            value=variant,
            expected="no value without --mission (a mission's schedule)",
        )
    variant = variant or "fast"
    if workers is not None and scheduler is not None and scheduler != "local":
        raise InputError(
            file="argument",
            field="--workers",
            value=workers,
            expected=f"no value with --scheduler {scheduler} (it sets the processes of a local cluster only)",
        )
    if workers is not None and workers > (os.cpu_count() or 1):
        typer.secho(
            f"warning: --workers {workers} on {os.cpu_count()} cores: the workers share the cores and each "
            "runs slower; one per core is the fastest",
            err=True,
            fg="yellow",
        )
    if mission is not None and (scenario is not None or duration is not None):
        raise InputError(
            file="argument",
            field="--scenario" if scenario is not None else "--duration",
            value=scenario or duration,
            expected="no value with --mission (the mission file sets the start, the schedule and the duration)",
        )
    folder = output_folder(out)
    T = quantity(duration, "time", "--duration", "s")
    with recorded_warnings() as said:
        if mission is not None:
            with console().status("trimming the configuration nodes and designing the controller ..."):
                study = mission_study(mission, dispersions, runs=runs, seed=seed, variant=variant, vehicle=aircraft)
        else:
            study = prepare_study(aircraft, dispersions, scenario=scenario, runs=runs, seed=seed, duration=T)
    print_warnings(said)
    run = run_mission_montecarlo if mission is not None else run_montecarlo
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    err = Console(stderr=True)
    with Progress(
        TextColumn("runs"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        console=err,
        transient=True,
        disable=not sys.stderr.isatty(),
    ) as bar:
        task = bar.add_task("runs", total=runs)
        with resumable(folder), live_warnings():
            res = run(
                study,
                out=folder,
                scheduler=scheduler,
                workers=workers,
                chunk=chunk,
                progress=lambda k, n: bar.update(task, completed=k),
            )
    stats = res.statistics()
    files = [res.file]
    if plot:
        files += res.plot(folder)
    info = res.info
    how = (
        "read from the finished file"
        if info["computed"] == 0
        else f"{info['computed']} computed ({info['scheduler']}, {info['workers']} worker"
        f"{'s' if info['workers'] != 1 else ''})" + (f", {info['reused']} resumed" if info["reused"] else "")
    )
    typer.echo(f"{runs} runs: {how} in {info['seconds']:.1f} s", err=True)
    none_flew = stats["failed"] == runs
    if none_flew:
        typer.secho(
            f"error: none of the {runs} runs could be flown (first: {stats['failed_runs']['first']}); "
            "the study has no statistics",
            err=True,
            fg="red",
        )
    elif stats["failed"]:
        typer.secho(
            f"warning: {stats['failed']} of {runs} runs could not be flown (first: "
            f"{stats['failed_runs']['first']}); the statistics are over the others",
            err=True,
            fg="yellow",
        )
    if json_out:
        echo_json(
            {
                "runs": runs,
                "seed": seed,
                "aircraft": aircraft,
                "scenario": scenario,
                "mission": mission,
                "dispersions": str(dispersions),
                "statistics": stats,
                "file": str(res.file),
                "files": [str(f) for f in files],
                "computed": info["computed"],
                "resumed": info["reused"],
            }
        )
        if none_flew:
            raise typer.Exit(2)
        return
    from rich.table import Table

    con = console()
    what = (
        f"the {study.mission.kind} mission ({study.mission.name}, {variant} schedule)"
        if mission is not None
        else study.aircraft.name + (f", {scenario}" if scenario else "")
    )
    con.print(f"{what}: {runs} runs, seed {seed}")
    tab = Table(title="dispersed parameters (SI)")
    for col in ("parameter", "distribution", "sample mean", "sample std"):
        tab.add_column(col, justify="left" if col in ("parameter", "distribution") else "right")
    for p in study.dispersions.parameters:
        key = next(k for k in stats["parameters"] if k.startswith(p.name))
        e = stats["parameters"][key]
        tab.add_row(key, p.describe(), f"{e['sample_mean']:.6g}", f"{e['sample_std']:.4g}")
    con.print(tab)
    tab = Table(title="probabilities (95 % Wilson intervals)")
    for col in ("event", "count", "probability", "interval"):
        tab.add_column(col, justify="left" if col == "event" else "right")
    for name, e in stats.get("mission_outcomes", {}).items():
        tab.add_row(
            f"mission: {name}",
            f"{e['count']} of {e['of']}",
            f"{e['probability']:.4f}",
            f"{e['interval'][0]:.4f} .. {e['interval'][1]:.4f}",
        )
    for name, e in stats["stop_reasons"].items():
        tab.add_row(
            f"stop: {name}",
            f"{e['count']} of {e['of']}",
            f"{e['probability']:.4f}",
            f"{e['interval'][0]:.4f} .. {e['interval'][1]:.4f}",
        )
    for name, e in stats["events"].items():
        tab.add_row(
            f"{name}: {e['condition']}",
            f"{e['count']} of {e['of']}",
            f"{e['probability']:.4f}",
            f"{e['interval'][0]:.4f} .. {e['interval'][1]:.4f}",
        )
    con.print(tab)
    tab = Table(title="outcomes (95 % intervals)")
    for col in ("outcome", "unit", "mean", "mean interval", "std", "5 %", "50 %", "95 %"):
        tab.add_column(col, justify="left" if col in ("outcome", "unit") else "right")
    for name, e in stats["outcomes"].items():
        if not e.get("n"):
            tab.add_row(name, e["unit"], "-", "-", "-", "-", "-", "-")
            continue
        tab.add_row(
            name,
            e["unit"],
            f"{e['mean']:.6g}",
            f"{e['mean_interval'][0]:.6g} .. {e['mean_interval'][1]:.6g}",
            f"{e['std']:.4g}",
            f"{e['p05']['value']:.6g}",
            f"{e['p50']['value']:.6g}",
            f"{e['p95']['value']:.6g}",
        )
    con.print(tab)
    for f in files:
        con.print(f"wrote {f}")
    if none_flew:
        raise typer.Exit(2)
