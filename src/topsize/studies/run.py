"""Running a study's cases (in this process, on this machine's cores or on a Dask cluster, see
:mod:`topsize.studies.execute`) into a run folder that survives crashes.

Run folder (every file written atomically: a temporary file, then a rename)::

    config.json            the resolved study (every default filled in)
    inputs.json            SHA-256 of the files it names (checked on resume)
    summary.json           cases, run time, evaluations, tables, "complete", cases without a feasible design
                           and missed optima (topsize.studies.checks)
    designs.parquet        every design evaluated: case, scenario, cycle, increment, run, generation,
                           genes, physical sizes, every metric, feasibility and its reason
    transitions.{parquet,csv}   one row per single-objective case: scenario, cycle, increment,
                           range_km, topology, physical sizes, metrics
    pareto.{parquet,csv}   one row per front point of each two-objective case
    fronts.{parquet,csv}   one row per two-objective case: method, points, hypervolume and its reference
                           point; with check_front, the exhaustive check (hypervolume ratio, points missed)
    front_missed.{parquet,csv}  the exhaustive front points a checked front misses (when there are any)
    convergence.{parquet,csv}   optimiser history per case and generation
    run.log                what ran when, and on which worker
    checkpoints/case-NNNN/ batch-*.parquet while the case runs (at most a second behind it), then
                           designs.parquet and result.json when it is done

``resume=True`` continues a run in the same folder: finished cases are read back, an interrupted case
replays its journal (see :mod:`topsize.store.journal`) and continues, so the tables equal those of an
uninterrupted run with the same seed.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path

import pandas as pd

from topsize.config import resolved
from topsize.execution import plan_workers
from topsize.simulate import resolve_cycle
from topsize.sizing.counts import total
from topsize.store.atomic import read_table, write_atomic, write_json, write_table
from topsize.store.run_folder import open_run_folder, prepare_run_folder, run_finished
from topsize.studies.cases import expand, scenario_configs, tables
from topsize.studies.checks import missed_optima
from topsize.studies.execute import run_cases
from topsize.studies.model import StudyConfig


@dataclass(frozen=True, eq=False)
class StudyRun:
    study: StudyConfig
    out_dir: Path | None
    tables: dict[str, pd.DataFrame]
    summary: dict


def run_study(study: StudyConfig, out_dir: str | Path | None = None, workers: int | None = None, quiet: bool = True,
              resume: bool = False, scheduler: str | None = None) -> StudyRun:
    """Run every case of ``study``; with ``out_dir`` write (or, with ``resume``, continue) its run folder.

    ``workers``: local worker processes (default: every usable core; 1 runs in this process);
    ``scheduler``: the address of a Dask cluster to run on instead (see :mod:`topsize.execution`).
    Every case is checked before the folder is touched; a new run's folder must be new or empty, and
    it is locked for the whole run, so that two runs never write one folder
    (:func:`~topsize.store.run_folder.open_run_folder`, which also removes the files of a new run
    that fails before it computes anything).
    """
    out = Path(out_dir) if out_dir else None
    # the memory check counts the cases that run at once on this machine
    cases = expand(study, 1 if scheduler else plan_workers(workers, 1 << 30).workers)
    if out is None:
        return _run(study, cases, None, workers, scheduler, quiet, resume)
    with open_run_folder(out, resolved(study), resume):
        return _run(study, cases, out, workers, scheduler, quiet, resume)


def _run(study: StudyConfig, cases: list, out: Path | None, workers: int | None, scheduler: str | None, quiet: bool,
         resume: bool) -> StudyRun:
    started = time.perf_counter()
    _log(out, f"start {study.name}: {len(cases)} cases{', resuming' if resume else ''}")
    ran = run_cases(cases, out, workers, scheduler, quiet, study.name, lambda message: _log(out, message),
                    lambda message: _note(out, message))
    results = ran.results
    frames = tables(results)
    summary = {
        "study": study.name,
        "cases": len(cases),
        "workers": ran.workers,
        "executed_on": ran.where,
        "seconds": time.perf_counter() - started,
        "evaluations": int(sum(r.get("evaluations", 0) for r in results)),
        "design_seconds": design_seconds(cases, results),
        "simulations": simulations(cases, results),
        "task_cpu_seconds": float(sum(r.get("cpu_seconds", 0.0) for r in results)),
        "tables": sorted(frames),
        "complete": True,
    }
    if "transitions" in frames:
        missing = frames["transitions"]["topology"].isna()
        summary["no_feasible_design"] = frames["transitions"].loc[missing, ["scenario", "cycle", "increment"]].to_dict("records")
        summary["missed_optima"] = missed_optima(frames["transitions"], scenario_configs(study))
    run = StudyRun(study, out, frames, summary)
    if out is not None:
        _write_tables(run)
        _log(out, f"finished in {summary['seconds']:.1f} s")
    return run


def design_seconds(cases: list, results: list[dict]) -> float:
    """Designs evaluated times the seconds of their case's cycle (repeats included), summed: the
    simulation work the study stands for (``topsize bench --study`` divides it by the wall time)."""
    samples = {c.cycle: resolve_cycle(c.config["cycle"]).n_samples for c in cases}
    return float(sum(r.get("evaluations", 0) * (c.increment * samples[c.cycle] - 1) for c, r in zip(cases, results)))


def simulations(cases: list, results: list[dict]) -> dict:
    """The study's simulation counts (:mod:`topsize.sizing.counts`): their ``total`` over the cases, and each
    case's (``cases``: its index, scenario, cycle and increment, the designs its optimiser evaluated, its
    counts). A case finished by an earlier run (resume) counts what that run counted (zeros for a run of an
    older topsize, which did not count)."""
    rows = [{"case": c.index, "scenario": c.scenario, "cycle": c.cycle, "increment": c.increment,
             "evaluations": int(r.get("evaluations", 0)), **total([r.get("simulations", {})])}
            for c, r in zip(cases, results)]
    return {"total": total([r.get("simulations", {}) for r in results]), "cases": rows}


def _note(out: Path | None, message: str) -> None:
    """A note the user must see (even with --quiet), also kept in the run log."""
    print(f"note: {message}", file=sys.stderr)
    _log(out, f"note: {message}")


def check_resumable(study: StudyConfig, out: Path) -> None:
    """Refuse to resume a folder that is not a run of this very study (naming what changed)."""
    prepare_run_folder(out, resolved(study), resume=True)


def study_finished(out: Path) -> bool:
    """Whether the study in ``out`` has computed every case and written every table (see
    :func:`~topsize.store.run_folder.run_finished`; a damaged table is named)."""
    return run_finished(out)


def _write_tables(run: StudyRun) -> None:
    out = run.out_dir
    for name, frame in run.tables.items():
        write_table(frame, out / f"{name}.parquet")
        write_table(frame, out / f"{name}.csv")
    designs = sorted((out / "checkpoints").glob("case-*/designs.parquet"))
    if designs:
        frame = pd.concat([read_table(path) for path in designs], ignore_index=True)
        write_table(frame, out / "designs.parquet")
    write_json(out / "summary.json", run.summary)


def _log(out: Path | None, message: str) -> None:
    if out is None:
        return
    path = out / "run.log"
    previous = path.read_text(encoding="utf-8") if path.is_file() else ""
    write_atomic(path, lambda tmp: tmp.write_text(f"{previous}{datetime.now():%Y-%m-%d %H:%M:%S} {message}\n", encoding="utf-8"))
