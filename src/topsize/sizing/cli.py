"""``topsize optimise CONFIG``: one optimisation from a YAML/TOML config."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pandas as pd
import typer
from rich.console import Console
from rich.table import Table

from topsize.console import output_console
from topsize.config import OptimiseConfig, config_from_mapping, load_optimise_config, resolved, with_overrides
from topsize.errors import TopsizeError
from topsize.execution import check_scheduler_option, open_executor, plan_workers, usable_cores
from topsize.execution.batches import MIN_CHUNK_WORK, SplitBatches
from topsize.kernels.warm import warm_kernels
from topsize.sizing.problem import JournalledProblem
from topsize.sizing.design import Design
from topsize.sizing.run import Outcome, build_problem, check_config, front_record, run_optimisation, seed_spread
from topsize.store.atomic import write_json, write_table
from topsize.store.journal import CaseJournal
from topsize.store.run_folder import open_run_folder, run_finished


def optimise_command(
    config: Path = typer.Argument(None, metavar="[CONFIG]", help="optimisation config (YAML or TOML); default: the built-in defaults"),
    method: str = typer.Option(None, "--method", "-m", metavar="METHOD", help="ga | exhaustive | nsga2 | weighted-sum (default: the config's)"),
    seed: int = typer.Option(None, "--seed", min=0, metavar="SEED", help="random seed (default: the config's)"),
    seeds: int = typer.Option(None, "--seeds", min=1, max=100, metavar="K", help="run K seeds (SEED .. SEED+K-1), keep the best "
                              "and report the spread of the optimum (default: the config's seeds, 1)"),
    out: Path = typer.Option(None, "--out", "-o", metavar="DIR", help="write a run folder here"),
    resume: Path = typer.Option(None, "--resume", metavar="DIR", help="continue the interrupted run in this folder"),
    as_json: bool = typer.Option(False, "--json", help="print one JSON object"),
    check_front: bool = typer.Option(False, "--check-front", help="two objectives: also run a strided exhaustive "
                                     "search and report the hypervolume ratio and the points the front misses"),
    check_stride: int = typer.Option(None, "--check-stride", min=1, help="stride of that search (default: the "
                                     "config's check_front, else 5)"),
    technology: str = typer.Option(None, "--technology", help="technology set: thesis-2014, 2022 or a file (default: the config's)"),
    workers: int = typer.Option(None, "--workers", "-w", metavar="N", help="local worker processes for large batches "
                                "and for compiling a first run's kernels (default: every usable core, started only when "
                                "a batch is large enough or kernels are missing; 1: this process)",
                                show_default=False),
    scheduler: str = typer.Option(None, "--scheduler", metavar="ADDRESS", help="simulate large batches on the Dask "
                                  "cluster whose scheduler is at this address, e.g. tcp://HOST:8786"),
) -> None:
    """Select the topology and size its components for the config's objective(s)."""
    if out and resume:
        raise TopsizeError("give either --out (a new run) or --resume (continue a run), not both.")
    plan_workers(workers, 1)
    check_scheduler_option(scheduler, workers)
    cfg = load_optimise_config(config) if config else OptimiseConfig()
    cfg = with_overrides(cfg, method, seed, seeds, technology)
    cfg = with_front_check(cfg, check_front, check_stride)
    check_config(cfg, str(config) if config else "the built-in defaults")  # once, before any folder is made
    folder = out or resume
    if folder is None:
        outcome = _optimise(cfg, build_problem(cfg, checked=True), workers, scheduler)
    else:
        with open_run_folder(folder, resolved(cfg), resume=resume is not None):
            if resume and run_finished(folder):
                typer.echo(f"{folder}: this run is already complete; nothing to do.", err=True)
                return
            problem = build_problem(cfg, CaseJournal(folder / "checkpoints" / "case-0000"), checked=True)
            outcome = _optimise(cfg, problem, workers, scheduler)
            write_outcome(outcome, folder)
    if as_json:
        typer.echo(json.dumps(outcome.summary()))
    else:
        _print(outcome)
        for warning in outcome.warnings():
            typer.echo(f"warning: {warning}.", err=True)
    if not outcome.result.feasible_found:
        raise typer.Exit(1)


DEFAULT_CHECK_STRIDE = 5


def with_front_check(config: OptimiseConfig, check_front: bool, stride: int | None) -> OptimiseConfig:
    """``config`` with the front check the command line asks for (``--check-stride`` alone implies it)."""
    if not check_front and stride is None:
        return config
    stride = stride or config.check_front or DEFAULT_CHECK_STRIDE
    return config_from_mapping({**resolved(config), "check_front": stride}, "--check-front")


def _optimise(cfg: OptimiseConfig, problem, workers: int | None, scheduler: str | None) -> Outcome:
    """Run the optimisation with its large batches split over workers (:class:`SplitBatches`)."""
    core = problem.problem if isinstance(problem, JournalledProblem) else problem
    warm_kernels(core.evaluator, core.topologies, min(workers or usable_cores(), usable_cores()))
    core.splitter = SplitBatches(lambda: _executor(workers, scheduler))
    try:
        outcome = run_optimisation(cfg, problem=problem)
    finally:
        core.splitter.close()
    if scheduler is not None and core.splitter.executor is None:
        typer.echo(f"note: --scheduler {scheduler} was not used: every batch of this run was small enough "
                   f"(under {2 * MIN_CHUNK_WORK:,} design-steps) to simulate in this process.", err=True)
    return outcome


def _executor(workers: int | None, scheduler: str | None):
    executor, note = open_executor(workers, scheduler, tasks=usable_cores())
    if note:
        typer.echo(f"note: {note}", err=True)
    return executor


def write_outcome(outcome: Outcome, out: Path) -> None:
    """Run folder of one optimisation: resolved config, result table (two objectives: also the front's
    hypervolume and check, and the exhaustive points it misses), design log, then the summary (with
    ``complete: true``, written last) and, as a study's cases are, the checkpoints tidied away: the
    design log holds every design they journalled."""
    records = [outcome.best] if outcome.best else (outcome.pareto or [])
    if records:
        write_table(_design_rows(records), out / ("best.csv" if outcome.pareto is None else "pareto.csv"))
    if outcome.pareto is not None:
        write_table(pd.DataFrame([front_record(outcome)]), out / "fronts.csv")
        if outcome.missed:
            write_table(_design_rows(outcome.missed), out / "front_missed.csv")
    if len(outcome.seed_runs) > 1:
        write_table(pd.DataFrame([{k: v for k, v in r.items() if k != "sizes"} | r.get("sizes", {})
                                  for r in outcome.seed_runs]), out / "seeds.csv")
    write_table(outcome.result.history, out / "convergence.csv")
    write_table(outcome.designs(), out / "designs.parquet")
    write_json(out / "summary.json", {**outcome.summary(), "complete": True})
    shutil.rmtree(out / "checkpoints", ignore_errors=True)


def _design_rows(records: list[Design]) -> pd.DataFrame:
    return pd.DataFrame([record.row() for record in records])


def _print(outcome: Outcome) -> None:
    console = output_console()
    result = outcome.result
    if not result.feasible_found:
        console.print(f"[bold red]{result.message}[/]")
        return
    records = [outcome.best] if outcome.best else outcome.pareto
    table = Table(title=f"{outcome.config.cycle} x{outcome.config.repeat}: {', '.join(outcome.config.objectives)} "
                        f"({result.evaluations} designs simulated in {result.seconds:.1f} s)")
    from topsize.objectives import parse_objective

    metrics = [parse_objective(o).metric for o in outcome.config.objectives]
    shown = list(dict.fromkeys([*metrics, "mass_kg", "cost_usd"]))   # one column a metric: `cost` is cost_usd
    for column in ("topology", "sizes", *shown):
        table.add_column(column)
    for record in records:
        sizes = ", ".join(f"{k}={v:.3g}" for k, v in record.sizes.items())
        m = record.metrics
        table.add_row(record.topology, sizes, *(f"{m[k]:.0f}" if k in ("mass_kg", "cost_usd") else f"{m[k]:.4g}"
                                                   for k in shown))
    console.print(table)
    spread = seed_spread(outcome)
    if spread is not None:
        seeds = Table(title=f"{spread['seeds']} seeds")
        for column in ("seed", "topology", *(["objective"] if outcome.pareto is None else ["front points"])):
            seeds.add_column(column)
        for r in outcome.seed_runs:
            value = (f"{r['objective']:.4g}" if r.get("objective") is not None else "-") if outcome.pareto is None \
                else str(r["points"])
            seeds.add_row(str(r["seed"]), r.get("topology") or ", ".join(r.get("topologies", [])) or "none", value)
        console.print(seeds)
        if outcome.pareto is None and "spread" in spread:
            relative = f" ({spread['relative_spread']:.2%} of the best)" if spread.get("relative_spread") is not None else ""
            console.print(f"spread of the optimum over the seeds: {spread['best']:.4g} .. {spread['worst']:.4g}, "
                          f"{spread['spread']:.3g}{relative}")
    if outcome.pareto is not None:
        _print_front_quality(console, outcome, metrics)


def _print_front_quality(console: Console, outcome: Outcome, metrics: list[str]) -> None:
    """The front's hypervolume, and the exhaustive check when one ran."""
    result, check = outcome.result, outcome.front_check
    console.print(f"hypervolume {result.hypervolume:.6g} (reference point {_point(result.reference)}); "
                  f"stopped: {result.stop_reason}")
    if check is None:
        return
    console.print(f"front check: exhaustive search, stride {check.stride}, {check.exhaustive_evaluations} designs "
                  f"in {check.exhaustive_seconds:.1f} s: {check.exhaustive_points} front points, "
                  f"{len(check.missed)} not covered within {check.tolerance:.0%}; hypervolume ratio "
                  f"{check.ratio:.4f} ({check.hypervolume:.6g} / {check.exhaustive_hypervolume:.6g}, "
                  f"reference point {_point(check.reference)})")
    if outcome.missed:
        table = Table(title="exhaustive front points the front misses")
        for column in ("topology", "sizes", *metrics):
            table.add_column(column)
        for record in outcome.missed:
            sizes = ", ".join(f"{k}={v:.3g}" for k, v in record.sizes.items())
            table.add_row(record.topology, sizes, *(f"{record.metrics[k]:.4g}" for k in metrics))
        console.print(table)


def _point(values) -> str:
    return "(" + ", ".join(f"{v:.6g}" for v in values) + ")"
