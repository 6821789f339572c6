"""Running a study's cases as tasks: which cases make a task, what a worker does, what the client keeps.

**Tasks.** Cases that simulate their designs alike (the same vehicle, cycle, topologies, component
models and energy management: a *chain*; scenarios that change only the objectives or the optimiser
share one) differ in the increment, and what they ask for. A task takes a run of consecutive
increments of one chain, longest first, so that a worker loads a chain's compiled kernels and cycle
once for several cases. In this process (one worker) a task is a whole chain; with ``n`` workers the
chains are cut into about ``TASKS_PER_WORKER * n`` tasks of about equal work (cases x steps), enough
for the scheduler to keep every worker busy to the end, few enough that the per-task overhead stays
small; a chain whose cases warm-start from each other (``warm_start``) stays one task, its cases in
order. Tasks start longest case first: the work of a case is known only roughly (a cycle on which
most designs fail early costs less per step), but its length bounds how late it may start. How the
cases are grouped never changes the tables: every case has its own seed (and a warm-started case
its neighbour's final population, which the same task computed just before, or the run folder holds).

A task's cases of one chain share an :class:`~topsize.sizing.shared_increments.IncrementShare`: a case marks
its kernel runs at the next shorter increments of the task, and a shorter case reads the designs a longer
one simulated from those snapshots (the same metrics, to the bit) instead of simulating them again.

**Workers** (:func:`run_task`) write nothing. They send the client a message per simulated batch (its
size, for the progress line, and with a run folder the batch itself, for the journal) and one per
finished case, and return each case's table rows and design log.

**The client** (:func:`run_cases`) is the only writer of the run folder: it journals the batches
(:class:`~topsize.store.journal.CaseJournal`, at most once a second per case and at the end of each
case), writes each finished case's result and designs, and logs which worker ran which case. On
resume, finished cases are read back and an interrupted case is sent with its journal, which answers
its batches until it reaches the point where it stopped.
"""

from __future__ import annotations

import json
import time
from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from topsize.errors import TopsizeError
from topsize.execution import Task, open_executor, send
from topsize.execution.messages import sending
from topsize.execution.progress import RunProgress
from topsize.simulate import resolve_cycle
from topsize.sizing.shared_increments import IncrementShare
from topsize.store.journal import CaseJournal, RelayedJournal
from topsize.studies.cases import Case, optimise_case

TASKS_PER_WORKER = 3
JOURNAL_SECONDS = 1.0


@dataclass(frozen=True)
class CasesRun:
    """Every case's result (in case order) and where the cases ran."""

    results: list[dict]
    workers: int
    where: str


SIMULATION_FIELDS = ("vehicle", "vehicle_changes", "cycle", "topologies", "technology", "components", "controller")


def _chain_key(case: Case) -> str:
    """Cases whose designs simulate alike: the same vehicle, cycle, topologies, component models and energy management
    (objectives, constraints, optimiser and seed only decide which designs are asked for)."""
    return json.dumps({k: case.config.get(k) for k in SIMULATION_FIELDS}, sort_keys=True, default=str)


def case_work(case: Case, samples: int) -> float:
    """Expected work of a case: the steps of its cycle (every generation simulates them per design)."""
    return float(case.increment * samples)


def plan_tasks(cases: list[Case], workers: int, samples: Callable[[Case], int]) -> list[list[Case]]:
    """Cases grouped into tasks: runs of one chain's increments, longest first (see the module docstring)."""
    chains: dict[str, list[Case]] = defaultdict(list)
    for case in cases:
        chains[_chain_key(case)].append(case)
    chains_cases = [sorted(chain, key=lambda c: -c.increment) for chain in chains.values()]
    if workers <= 1:
        return chains_cases
    share = sum(case_work(c, samples(c)) for c in cases) / (TASKS_PER_WORKER * workers)
    tasks = []
    for chain in chains_cases:
        work = [case_work(c, samples(c)) for c in chain]
        warm = any(c.warm_from is not None for c in chain)
        tasks.extend(_split(chain, work, 1 if warm else max(1, min(len(chain), round(sum(work) / share)))))
    return tasks


def _split(chain: list[Case], work: list[float], parts: int) -> list[list[Case]]:
    """``chain`` cut into ``parts`` runs of consecutive cases of about equal work."""
    target = sum(work) / parts
    runs, current, done = [], [], 0.0
    for case, w in zip(chain, work):
        left = parts - len(runs) - 1          # runs still to make after the current one
        if current and left > 0 and abs(done + w - target) > abs(done - target):
            runs.append(current)
            current, done = [], 0.0
        current.append(case)
        done += w
    runs.append(current)
    return runs


def run_task(cases: list[Case], journals: list[pd.DataFrame | None] | None,
             populations: dict[int, list] | None = None) -> list[tuple[dict, pd.DataFrame | None]]:
    """What a worker does with a task: optimise its cases, longest increment first. ``journals`` (one per
    case, ``None`` for no run folder) are what the client holds of each case; each case's new batches are
    sent to the client as they are simulated. ``populations``: final populations of finished cases (by
    index) that a case of the task warm-starts from; the task's own cases add theirs."""
    done = []
    populations = dict(populations or {})
    shares: dict[str, IncrementShare] = {}
    for i, case in enumerate(cases):
        chain = _chain_key(case)
        if chain not in shares:
            shares[chain] = IncrementShare(tuple(c.increment for c in cases if _chain_key(c) == chain),
                                           resolve_cycle(case.config["cycle"]).n_samples)
        shares[chain].release_above(case.increment)
        journal = RelayedJournal(case.index, journals[i], send) if journals is not None else None
        cpu = time.process_time()
        start = None
        if case.warm_from is not None:
            if case.warm_from not in populations:
                raise TopsizeError(f"case {case.index} warm-starts from case {case.warm_from}, whose result holds no "
                                   "final population (a run folder of an older topsize?); delete that case's "
                                   "result.json under checkpoints/ to compute it again on resume.")
            start = np.asarray(populations[case.warm_from], dtype=np.int64)
        result, designs = optimise_case(case, journal, start, shares[chain])
        if "population" in result:
            populations[case.index] = result["population"]
        result["cpu_seconds"] = time.process_time() - cpu
        if sending():
            send({"kind": "case", "case": case.index})
        done.append((result, designs))
    return done


class _Client:
    """The client's side of the messages: progress, and the journal of every case."""

    def __init__(self, journals: dict[int, CaseJournal], progress: RunProgress, work: dict[int, float]):
        self.journals = journals
        self.progress = progress
        self.work = work
        self.finished: set[int] = set()
        self._counted: set[int] = set()
        self._flushed: dict[int, float] = {}

    def case_done(self, case: int) -> None:
        """Advance the bar for a case (on its message, or with its result if that came first)."""
        if case not in self._counted:
            self._counted.add(case)
            self.progress.case_done(self.work[case])

    def on_message(self, message: dict) -> None:
        kind = message.get("kind")
        if kind == "designs":
            self.progress.simulated(int(message["count"]))
        elif kind == "batch" and message["case"] in self.journals and message["case"] not in self.finished:
            case = message["case"]
            journal = self.journals[case]
            journal.add(message["table"])
            now = time.perf_counter()
            if now - self._flushed.setdefault(case, now) >= JOURNAL_SECONDS:
                journal.flush()
                self._flushed[case] = now
        elif kind == "case":
            self.case_done(message["case"])
            if message["case"] in self.journals and message["case"] not in self.finished:
                self.journals[message["case"]].flush()


def run_cases(cases: list[Case], out: Path | None, workers: int | None, scheduler: str | None, quiet: bool,
              title: str, log: Callable[[str], None], note: Callable[[str], None]) -> CasesRun:
    """Run every case not already finished in ``out`` and return all results (see the module docstring)."""
    journals = {c.index: CaseJournal(out / "checkpoints" / f"case-{c.index:04d}") for c in cases} if out else {}
    results: dict[int, dict] = {}
    for index, journal in journals.items():
        if (finished := journal.finished()) is not None:
            results[index] = finished
    todo = [c for c in cases if c.index not in results]
    samples_of = {c.cycle: resolve_cycle(c.config["cycle"]).n_samples for c in todo}

    def samples(case: Case) -> int:
        return samples_of[case.cycle]

    work = {c.index: case_work(c, samples(c)) for c in todo}
    if not todo:
        return CasesRun([results[c.index] for c in cases], 0, "nothing left to run")
    executor, lowered = open_executor(workers, scheduler, len(todo))
    if lowered:
        note(lowered)
    with executor:
        groups = plan_tasks(todo, executor.workers, samples)
        log(f"{len(todo)} cases in {len(groups)} tasks on {executor.where}")
        tasks = [Task(f"cases-{group[0].index:04d}-{group[-1].index:04d}", run_task,
                      (group, [journals[c.index].table() for c in group] if out else None,
                       {c.warm_from: results[c.warm_from]["population"] for c in group
                        if c.warm_from in results and "population" in results[c.warm_from]}),
                      cost=max(work[c.index] for c in group)) for group in groups]
        with RunProgress(title, len(cases), sum(work.values()), quiet, done_cases=len(results)) as progress:
            client = _Client(journals, progress, work)
            for done in executor.run(tasks, client.on_message):
                for result, designs in done.result:
                    index = result["case"]
                    client.finished.add(index)
                    if out is not None:
                        journals[index].finish(result, designs)
                    results[index] = result
                    client.case_done(index)
                    log(f"case {index} ({result_label(result)}) done: {result['evaluations']} designs "
                        f"({simulated_label(result)}) in {result['seconds']:.1f} s on {done.worker}")
        where = executor.where
        count = executor.workers
    return CasesRun([results[c.index] for c in cases], count, where)


def simulated_label(result: dict) -> str:
    """What a case simulated (:mod:`topsize.sizing.counts`), for the run log."""
    counts = result.get("simulations", {})
    return (f"{counts.get('simulated', 0)} simulated, {counts.get('shared', 0)} read from a longer increment, "
            f"{counts.get('ruled_out', 0)} ruled out")


def result_label(result: dict) -> str:
    rows = result["transitions"] or result["pareto"]
    if not rows:
        return f"case {result['case']}"
    row = rows[0]
    return f"{row['scenario']} / {row['cycle']} x{row['increment']}"
