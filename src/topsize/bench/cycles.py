"""``topsize bench``: simulation throughput in design-seconds per second, on one core.

For each topology a batch of random designs that complete the cycle (drawn uniformly over the size
bounds, infeasible ones replaced by feasible ones so that every design runs the whole cycle) is
simulated after a warm-up run that compiles the kernel; the figure is
``designs x cycle seconds / wall time`` of the best of three timed runs. The kernel is single-threaded.
``--controller ecms|dp`` runs every hybrid with that energy management instead of its rule (the stage
tables, the factor search or the backward induction and the trip, all per design, are in the time) and
measures only the topologies that have a power split to manage, and gives its time per design too (DP's
target: 20 ms per design on the WLTC, ``topsize bench --controller dp --cycle wltc-class3b``).
With ``--performance`` the full-load performance figures of the same designs (:mod:`topsize.performance`)
are timed the same way, and both costs are given per design. Each case's step is shown on standard
error as it starts (:class:`~topsize.execution.progress.StepProgress`).
"""

from __future__ import annotations

import json
import time

import numpy as np
import typer
from rich.table import Table

from topsize import limits
from topsize.components import sized
from topsize.components.component_set import ComponentSet
from topsize.cycles import list_cycles, load_cycle
from topsize.console import output_console
from topsize.errors import TopsizeError
from topsize.execution.progress import StepProgress
from topsize.performance.full_load import PerformanceEvaluator
from topsize.simulate import evaluator
from topsize.controllers.energy_management import ENERGY_MANAGEMENT
from topsize.simulate.evaluate import Evaluator
from topsize.topologies import list_topologies, load_topology


def feasible_random_sizes(topology, n: int, evaluate: Evaluator, components: ComponentSet,
                          rng: np.random.Generator) -> np.ndarray:
    """``n`` placeholder-size rows of ``topology`` that complete the cycle."""
    sizes = np.full((n, 4), np.nan)
    for column, component in enumerate(topology.gene_components()):
        if sized(component):
            bounds = components.bounds(component)
            sizes[:, column] = rng.uniform(bounds.lower, bounds.upper, n)
    feasible = evaluate.evaluate([topology], np.zeros(n, dtype=np.int64), sizes)["feasible"].to_numpy()
    ok = sizes[feasible]
    if len(ok) == 0:
        raise TopsizeError(f"bench: no random {topology.name} design completes this cycle; try another --cycle.")
    return ok[np.arange(n) % len(ok)]


def measure(topology_name: str, cycle: str, designs: int, vehicle: str = "thesis-e-segment", seed: int = 0,
            controller: str = "rule", performance: bool = False) -> dict:
    components = ComponentSet()
    evaluate = evaluator(vehicle, cycle, components=components, controller=controller)
    topology = load_topology(topology_name)
    sizes = feasible_random_sizes(topology, designs, evaluate, components, np.random.default_rng(seed))
    batch = evaluate.prepare([topology], np.zeros(designs, dtype=np.int64), sizes)[0]
    best = _best_of_three(evaluate.run, batch)
    result = {"topology": topology.name, "cycle": cycle, "designs": designs, "controller": evaluate.management(topology),
              "design_seconds_per_second": designs * evaluate.steps.n_steps / best, "seconds": best,
              "ms_per_design": best / designs * 1e3}
    if performance:
        stage = PerformanceEvaluator(evaluate.vehicle, components)
        result.update(cycle_us_per_design=best / designs * 1e6,
                      performance_us_per_design=_best_of_three(stage.raw, batch) / designs * 1e6)
    return result


def _best_of_three(run, batch) -> float:
    """Shortest wall time of three calls of ``run(batch)``, after a warm-up that compiles or loads the kernel."""
    run(batch.take(np.arange(min(8, batch.n))))
    best = np.inf
    for _ in range(3):
        start = time.perf_counter()
        run(batch)
        best = min(best, time.perf_counter() - start)
    return best


def bench_command(
    cycle: str = typer.Option("cadc", "--cycle", "-c", metavar="NAME|FILE", help=f"cycle to simulate ({', '.join(list_cycles())} or a CSV file)"),
    topology: list[str] = typer.Option(None, "--topology", "-t", metavar="NAME|FILE", help=f"topologies, once each (default: all built-in: {', '.join(list_topologies())})"),
    designs: int = typer.Option(10000, "--designs", "-n", min=1, metavar="N", help="designs per batch"),
    controller: str = typer.Option("rule", "--controller", metavar="|".join(ENERGY_MANAGEMENT), help="energy management of the hybrids (ecms, dp: only the topologies with a power split are measured)"),
    as_json: bool = typer.Option(False, "--json", help="print one JSON object"),
    performance: bool = typer.Option(False, "--performance", help="also time the performance figures per design"),
    fronts: bool = typer.Option(False, "--fronts", help="instead: the default two-objective front against the "
                                "stride-5 exhaustive search, side by side (coverage, hypervolume, time)"),
    case: list[str] = typer.Option(None, "--case", metavar="NAME", help="with --fronts: cases (default: the four acceptance cases)"),
    seeds: str = typer.Option("1,2,3,4,5", "--seeds", metavar="LIST", help="with --fronts: comma-separated seeds"),
    study: str = typer.Option(None, "--study", metavar="NAME|FILE", help="time this whole study instead (built-in name or file)"),
    quick: bool = typer.Option(False, "--quick", help="with --study: its quick version"),
    workers: list[int] = typer.Option(None, "--workers", "-w", metavar="N", help="with --study: worker counts to time, once each "
                                      "(default: 1 and every usable core)"),
    scheduler: str = typer.Option(None, "--scheduler", metavar="ADDRESS", help="with --study: also time it on this Dask cluster"),
    first_run: bool = typer.Option(False, "--first-run", help="instead: a fresh install's first `topsize optimise` "
                                   "(built-in defaults, every cache empty, a child process; target 30 s)"),
) -> None:
    """Measure simulation throughput (design-seconds simulated per second, one core), a study's, or a first run's."""
    if first_run:
        given = {"--study": study is not None, "--fronts": fronts, "--topology": topology, "--case": case,
                 "--workers": workers, "--scheduler": scheduler, "--performance": performance, "--quick": quick,
                 "--controller": controller != "rule"}
        ignored = [name for name, used in given.items() if used]
        if ignored:
            raise TopsizeError(f"bench --first-run: times the built-in `topsize optimise` as a new user's first run; "
                               f"{', '.join(ignored)} would change nothing there: leave "
                               f"{'it' if len(ignored) == 1 else 'them'} out (only --json goes with --first-run).")
        _bench_first_run(as_json)
        return
    if study is not None:
        if scheduler is not None:
            from topsize.execution import check_scheduler_address

            check_scheduler_address(scheduler)
        _bench_study(study, quick, workers, scheduler, as_json)
        return
    if scheduler is not None or workers:
        raise TopsizeError(f"{'--scheduler' if scheduler is not None else '--workers'}: times a whole study; "
                           f"give it with --study NAME|FILE (the kernel benchmark runs in this process).")
    if fronts:
        from topsize.bench.fronts import print_fronts

        print_fronts(case, seeds, as_json)
        return
    if controller not in ENERGY_MANAGEMENT:
        raise TopsizeError(f"bench --controller: {controller!r} is not an energy management; choose one of "
                           f"{', '.join(ENERGY_MANAGEMENT)}.")
    names = topology or list_topologies()
    if controller != "rule":
        probe = evaluator("thesis-e-segment", cycle, controller=controller)
        names = [n for n in names if probe.management(load_topology(n)) == controller]
        if not names:
            raise TopsizeError(f"bench --controller {controller}: none of the topologies has a power split to manage.")
    steps = load_cycle(cycle).n_samples - 1
    # per topology: the feasibility draw, the warm-up and three timed runs of the batch
    limits.check("--designs", f"benchmarking {len(names)} topolog{'y' if len(names) == 1 else 'ies'} on {cycle}",
                 designs, steps, work=designs * steps * len(names) * 4)
    steps = StepProgress("bench").track(names, lambda name: f"{name} on {cycle}, {designs} designs")
    results = [measure(name, cycle, designs, controller=controller, performance=performance) for name in steps]
    if as_json:
        typer.echo(json.dumps({"results": results}))
        return
    table = Table(title=f"topsize bench: {designs} designs on {cycle}, one core, {controller} energy management")
    columns = ["topology", "design-seconds/s", "batch wall time (s)"] + (["ms/design"] if controller != "rule" else [])
    columns += ["cycle (µs/design)", "performance figures (µs/design)"] if performance else []
    for column in columns:
        table.add_column(column, justify="right")
    for r in results:
        cells = [r["topology"], f"{r['design_seconds_per_second']:.3g}", f"{r['seconds']:.3f}"]
        cells += [f"{r['ms_per_design']:.2f}"] if controller != "rule" else []
        if performance:
            cells += [f"{r['cycle_us_per_design']:.1f}", f"{r['performance_us_per_design']:.1f}"]
        table.add_row(*cells)
    output_console().print(table)


def _bench_first_run(as_json: bool) -> None:
    from topsize.bench.first_run import measure_first_run

    StepProgress("bench --first-run").note("topsize optimise on the built-in defaults, every cache empty")
    result = measure_first_run()
    if as_json:
        typer.echo(json.dumps({"results": [result]}))
        return
    table = Table(title="topsize bench --first-run: a fresh install's first optimise (built-in defaults, every cache "
                        "empty)")
    for column in ("command", "wall time (s)", "target (s)", "user CPU (s)", "system CPU (s)", "designs",
                   "optimisation (s)"):
        table.add_column(column, justify="right")
    table.add_row(result["command"], f"{result['seconds']:.1f}", f"{result['target_seconds']:.0f}",
                  f"{result['user_cpu_seconds']:.1f}", f"{result['system_cpu_seconds']:.1f}",
                  f"{result['designs']:,}", f"{result['optimisation_seconds']:.1f}")
    output_console().print(table)


def _bench_study(spec: str, quick: bool, workers: list[int] | None, scheduler: str | None, as_json: bool) -> None:
    from topsize.execution import plan_workers, usable_cores
    from topsize.bench.studies import measure_study

    counts = list(dict.fromkeys(workers or [1, usable_cores()]))
    for count in counts:
        plan_workers(count, 1)
    runs = [{"workers": count} for count in counts] + ([{"scheduler": scheduler}] if scheduler else [])
    steps = StepProgress(f"bench --study {spec}").track(runs, lambda run: f"{run.get('workers') or run['scheduler']} "
                                                        f"worker{'s' if run.get('workers') != 1 else ''}")
    results = [measure_study(spec, quick, quiet=False, **run) for run in steps]
    if as_json:
        typer.echo(json.dumps({"results": results}))
        return
    table = Table(title=f"topsize bench --study {spec}{' --quick' if quick else ''} (run folder included, no report)")
    for column in ("workers", "wall time (s)", "CPU time (s)", "designs", "design-seconds/s", "speed-up"):
        table.add_column(column, justify="right")
    first = results[0]["seconds"]
    for r in results:
        table.add_row(f"{r['workers']} ({r['executed_on']})", f"{r['seconds']:.1f}", f"{r['cpu_seconds']:.1f}",
                      f"{r['designs']:,}", f"{r['design_seconds_per_second']:.3g}", f"{first / r['seconds']:.2f}")
    output_console().print(table)
    for r in results:
        output_console().print(simulations_table(r))


def simulations_table(result: dict) -> Table:
    """A study run's simulations per case (:mod:`topsize.sizing.counts`): what each case's optimiser evaluated,
    ruled out, read from a longer increment and simulated, and the design-seconds simulated with and without
    that sharing."""
    where = f"{result['workers']} worker{'s' if result['workers'] != 1 else ''}"
    table = Table(title=f"simulations per case, {where} (design-seconds: the kernel's steps, without sharing = "
                        "simulated + read)")
    for column in ("case", "evaluated", "ruled out", "read from longer", "simulated", "design-s simulated",
                   "design-s without sharing", "saved"):
        table.add_column(column, justify="right")
    rows = result["simulations"]["cases"]
    for row in [*rows, {"case": None, "evaluations": sum(r["evaluations"] for r in rows),
                        **result["simulations"]["total"]}]:
        label = "all" if row["case"] is None else f"{row['case']} {row['scenario']} / {row['cycle']} x{row['increment']}"
        without = row["simulated_steps"] + row["shared_steps"]
        table.add_row(label, f"{row['evaluations']:,}", f"{row['ruled_out']:,}", f"{row['shared']:,}",
                      f"{row['simulated']:,}", f"{row['simulated_steps']:.3g}", f"{without:.3g}",
                      f"{row['shared_steps'] / without:.1%}" if without else "-")
    return table
