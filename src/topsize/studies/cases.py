"""Expanding a study into cases and optimising one case (in this process or on a worker)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pandas as pd

from topsize import limits
from topsize.components import MASS_PARTS, SIZE_KEYS
from topsize.config import OptimiseConfig, deep_merge, resolved
from topsize.config_io import load_model
from topsize.errors import TopsizeError
from topsize.lifecycle.uncertainty import Uncertainty, front_rows, summary_rows, winners
from topsize.objectives import parse_objective
from topsize.optimise.methods import WARM_STARTS
from topsize.sizing.design import Design
from topsize.sizing.problem import JournalledProblem
from topsize.sizing.run import (RunSize, build_problem, check_config, front_record, run_optimisation,
                                run_size, seed_spread, vehicle_of)
from topsize.sizing.shared_increments import IncrementShare
from topsize.store.journal import RelayedJournal
from topsize.simulate import cycle_steps
from topsize.studies.model import StudyConfig, case_seeds

SIZE_COLUMNS = list(SIZE_KEYS)


@dataclass(frozen=True)
class Case:
    index: int
    scenario: str
    cycle: str
    increment: int
    config: dict          # resolved OptimiseConfig as plain data (picklable, hashable as JSON)
    uncertainty: dict | None = None   # the study's Uncertainty as plain data, or None
    warm_from: int | None = None      # the case whose final population this one starts from (warm_start)


class _Sweep(NamedTuple):
    """One scenario on one cycle: its increments, and what each case may simulate."""

    scenario: str
    cycle: str
    config: OptimiseConfig
    size: RunSize         # the designs of a case's batches and run
    samples: int          # samples of one cycle (a case of k repeats drives k * samples - 1 steps)
    cycle_km: float
    count: int            # increments
    total: int            # their repeats, summed
    top: int              # the largest


def expand(study: StudyConfig, workers: int = 1) -> list[Case]:
    """Every (scenario, cycle, increment) in a fixed order, each with its own seed.

    Everything is checked before the list is built (so before a run folder is made): each scenario's
    configuration (:func:`topsize.sizing.run.check_config`), its cycles, the number of cases and the
    work all of them may ask for, and the memory of the largest case times the cases that
    run at once (``workers``), against :mod:`topsize.limits`.
    """
    base = resolved(study.base)
    sweeps = []
    for scenario in study.scenarios:
        where = f"study {study.name}: scenarios[{scenario.name}]"
        scenario_config = load_model(OptimiseConfig, deep_merge(base, scenario.changes), f"{where}.changes")
        size = _check(scenario_config, where)
        vehicle = vehicle_of(scenario_config)
        for cycle in scenario.cycles or study.cycles:
            try:
                one = cycle_steps(vehicle, cycle)
            except TopsizeError as error:
                raise TopsizeError(f"{where}: cycles: {error}") from None
            cycle_km = one.distance_m / 1e3
            sweeps.append(_Sweep(scenario.name, cycle, scenario_config, size, len(one.speed_mps) + 1, cycle_km,
                                 *study.increments.plan(cycle_km)))
    _check_size(study, sweeps, workers)
    if study.uncertainty is not None:
        for scenario in study.scenarios:
            _check_uncertainty(study, scenario.name, next(w.config for w in sweeps if w.scenario == scenario.name))
    uncertainty = study.uncertainty.model_dump() if study.uncertainty is not None else None
    planned = [(w.scenario, w.cycle, k, resolved(w.config)) for w in sweeps for k in study.increments.for_cycle(w.cycle_km)]
    warms = {w.scenario for w in sweeps if study.warm_start and w.config.method in WARM_STARTS}
    seeds = case_seeds(study.seed, len(planned))
    return [Case(i, s, c, k, {**cfg, "cycle": c, "repeat": k, "seed": seed, "check_front": _check_stride(study, cfg)},
                 uncertainty, _warm_from(planned, i) if s in warms else None)
            for i, ((s, c, k, cfg), seed) in enumerate(zip(planned, seeds))]


def _warm_from(planned: list[tuple], i: int) -> int | None:
    """The case of the next longer increment of case ``i``'s scenario and cycle (the planned cases of a
    sweep are in ascending increments); None for the longest."""
    same_sweep = i + 1 < len(planned) and planned[i + 1][:2] == planned[i][:2]
    return i + 1 if same_sweep else None


def _check_uncertainty(study: StudyConfig, scenario: str, config: OptimiseConfig) -> None:
    """Uncertainty needs minimised objectives of which at least one is life-cycle (the samples change
    nothing else) and inputs within their sensible ranges."""
    where = f"study {study.name}: uncertainty"
    objectives = [parse_objective(o) for o in config.objectives]
    if any(o.maximise for o in objectives) or not any(o.metric.startswith(("lca_", "tco_")) for o in objectives):
        raise TopsizeError(f"{where}: scenario {scenario} optimises {', '.join(o.label for o in objectives)}; "
                           "uncertainty re-chooses the optimum (one objective) or the front (two) of minimised "
                           "objectives of which one is life-cycle (lca_co2, tco, or one of their lca_*/tco_* "
                           "parts), the only metrics its inputs change.")
    study.uncertainty.check_against(config.components.lifecycle, where)


def _check_stride(study: StudyConfig, config: dict) -> int | None:
    """The case's own check_front, else the study's for a two-objective case."""
    if config.get("check_front") is not None or len(config["objectives"]) != 2:
        return config.get("check_front")
    return study.check_front


def _check_size(study: StudyConfig, sweeps: list[_Sweep], workers: int) -> None:
    """The study's cases, and the work of all of them, within :mod:`topsize.limits`."""
    cases = sum(w.count for w in sweeps)
    limits.check_cases(f"study {study.name}: increments", cases)
    work = sum(w.size.designs * (w.total * w.samples - w.count) * w.config.seeds for w in sweeps)
    largest = max(sweeps, key=lambda w: limits.memory_bytes(w.size.batch, w.top * w.samples, rounds=w.size.rounds))
    steps = largest.top * largest.samples - 1
    memory = limits.memory_bytes(largest.size.batch, steps, rounds=largest.size.rounds)
    limits.check(f"study {study.name}: increments and optimiser.settings",
                 f"{cases:,} cases (the largest: {largest.size.source}, {largest.size.batch:,} designs a batch, at "
                 f"most {largest.size.designs:.3g} a run, on {largest.cycle} x{largest.top})", largest.size.batch,
                 steps, cases, work=work, memory=memory * max(1, min(workers, cases)), rounds=largest.size.rounds)


def scenario_configs(study: StudyConfig) -> dict[str, OptimiseConfig]:
    """Each scenario's optimisation config: the base with the scenario's changes."""
    base = resolved(study.base)
    return {s.name: load_model(OptimiseConfig, deep_merge(base, s.changes), f"scenarios[{s.name}].changes")
            for s in study.scenarios}


def _check(config: OptimiseConfig, where: str) -> RunSize:
    """Catch a scenario's mistakes before any case runs, with the scenario in the message; the
    batches its optimiser may simulate."""
    try:
        check_config(config, where, check_limits=False)
        return run_size(config, len(config.topologies))
    except TopsizeError as error:
        raise TopsizeError(f"{where}: {error}") from None


def optimise_case(case: Case, journal: RelayedJournal | None = None, start: np.ndarray | None = None,
                  share: IncrementShare | None = None) -> tuple[dict, pd.DataFrame | None]:
    """Optimise one case: rows for the transition table (one objective) or the Pareto table (two),
    and, with a ``journal`` (which may answer batches from an earlier run), its design log; ``start`` the
    starting population of a warm-started case; ``share`` its chain's snapshots of longer increments
    (:mod:`topsize.sizing.shared_increments`). A GA case's result keeps its final ``population``.
    """
    config = OptimiseConfig.model_validate(case.config)
    problem = build_problem(config, journal, checked=True)          # checked by expand
    if share is not None:
        (problem.problem if isinstance(problem, JournalledProblem) else problem).share = (share, case.increment)
    outcome = run_optimisation(config, problem=problem, start=start)
    result = _case_result(case, outcome)
    population = getattr(outcome.result, "population", None)
    if population is not None:
        result["population"] = population.tolist()
    if journal is None:
        return result, None
    designs = outcome.designs()
    designs.insert(0, "increment", case.increment)
    designs.insert(0, "cycle", case.cycle)
    designs.insert(0, "scenario", case.scenario)
    designs.insert(0, "case", case.index)
    return result, designs


def _case_result(case: Case, outcome) -> dict:
    """Table rows of a case; run time and the simulation counts (:mod:`topsize.sizing.counts`: a resumed case
    reads what its journal holds instead) are kept apart so that a resumed run's tables equal a fresh one's."""
    key = {"scenario": case.scenario, "cycle": case.cycle, "increment": case.increment,
           "range_km": outcome.problem.steps.distance_m / 1e3}
    evaluations = int(outcome.result.evaluations)
    common = {"case": case.index, "evaluations": evaluations, "seconds": float(outcome.result.seconds),
              "simulations": outcome.problem.counts.as_dict(), "history": _history(case, outcome)}
    checks = {"warnings": "; ".join(outcome.warnings())}
    spread = seed_spread(outcome)
    if spread is not None:
        checks.update(seeds=spread["seeds"], seeds_agree=spread["agree"])
        if "spread" in spread:
            checks.update(seed_topologies=", ".join(str(t) for t in spread["topologies"]), seed_spread=spread["spread"])
    if outcome.pareto is None:
        record = _row(key, outcome.best) if outcome.best else {**key, "topology": None}
        record.update(evaluations=evaluations, feasible_found=outcome.best is not None,
                      infeasible_reasons="; ".join(f"{r} ({n})" for r, n in outcome.result.infeasible_reasons.items()),
                      **checks)
        uncertain = (case_uncertainty(case, outcome, key) if case.uncertainty is not None and outcome.best
                     else [])
        return {**common, "transitions": [record], "pareto": [], "uncertainty": uncertain}
    rows = [{**_row(key, design), "evaluations": evaluations, **checks} for design in outcome.pareto]
    missed = [_row(key, design) for design in outcome.missed or []]
    uncertain = case_front_uncertainty(case, outcome, key) if case.uncertainty is not None else []
    return {**common, "transitions": [], "pareto": rows, "fronts": [_front_row(case, key, outcome)], "missed": missed,
            "front_uncertainty": uncertain}


def _front_row(case: Case, key: dict, outcome) -> dict:
    """One row of the fronts table (:func:`topsize.sizing.run.front_record`)."""
    return {"case": case.index, **key, **front_record(outcome)}


def _candidates(outcome, count: int, objectives: int) -> pd.DataFrame:
    """The best ``count`` feasible designs of each topology the optimiser evaluated by each objective
    (their union), with their metrics (read from the journal when the case keeps one, else simulated again)."""
    log = outcome.result.designs
    genes = [c for c in log.columns if c.startswith("gene_")]
    feasible = log[log["feasible"]].drop_duplicates(genes)
    chosen = pd.concat([feasible.sort_values(f"objective_{j}", kind="stable").groupby(genes[-1], sort=False).head(count)
                        for j in range(objectives)]).drop_duplicates(genes)
    table = outcome.problem.metrics(chosen[genes].to_numpy(dtype=np.int64))
    return table[table["feasible"]].reset_index(drop=True)


def case_uncertainty(case: Case, outcome, key: dict) -> list[dict]:
    """The case's optimum re-chosen under the study's samples (:mod:`topsize.lifecycle.uncertainty`): the
    best ``candidates`` feasible designs of each topology the optimiser evaluated, with their metrics
    (:func:`_candidates`), ranked under every sample."""
    settings = Uncertainty.model_validate(case.uncertainty)
    table = _candidates(outcome, settings.candidates, 1)
    metric = parse_objective(outcome.config.objectives[0]).metric
    problem = outcome.problem
    topologies = {t.name: t for t in problem.topologies}
    names, best, values = winners(table, topologies, problem.components, metric, settings, MASS_PARTS)
    return summary_rows(key, names, best, values, table, metric)


def case_front_uncertainty(case: Case, outcome, key: dict) -> list[dict]:
    """A two-objective case's front re-evaluated under the study's samples: the best ``candidates``
    feasible designs of each topology by each objective, and the front's own designs, with the front of
    each sample taken among them (:func:`topsize.lifecycle.uncertainty.front_rows`)."""
    settings = Uncertainty.model_validate(case.uncertainty)
    table = _candidates(outcome, settings.candidates, 2)
    metrics = [parse_objective(o).metric for o in outcome.config.objectives]
    problem = outcome.problem
    topologies = {t.name: t for t in problem.topologies}
    return front_rows(key, table, topologies, problem.components, metrics, settings, MASS_PARTS)


def _row(key: dict, design: Design) -> dict:
    return {**key, **design.row(SIZE_COLUMNS)}


def _history(case: Case, outcome) -> list[dict]:
    history = outcome.result.history.copy()
    history.insert(0, "case", case.index)
    history.insert(1, "scenario", case.scenario)
    history.insert(2, "cycle", case.cycle)
    history.insert(3, "increment", case.increment)
    return history.to_dict("records")


def tables(results: list[dict]) -> dict[str, pd.DataFrame]:
    """Assemble the case results (in case order) into the study's tables."""
    results = sorted(results, key=lambda r: r["case"])
    out = {}
    transitions = [row for r in results for row in r["transitions"]]
    pareto = [row for r in results for row in r["pareto"]]
    if transitions:
        out["transitions"] = pd.DataFrame(transitions)
    if pareto:
        out["pareto"] = pd.DataFrame(pareto)
    fronts = [row for r in results for row in r.get("fronts", [])]
    if fronts:
        out["fronts"] = pd.DataFrame(fronts)
    missed = [row for r in results for row in r.get("missed", [])]
    if missed:
        out["front_missed"] = pd.DataFrame(missed)
    uncertainty = [row for r in results for row in r.get("uncertainty", [])]
    if uncertainty:
        out["uncertainty"] = pd.DataFrame(uncertainty)
    front_uncertainty = [row for r in results for row in r.get("front_uncertainty", [])]
    if front_uncertainty:
        out["front_uncertainty"] = pd.DataFrame(front_uncertainty)
    out["convergence"] = pd.DataFrame([row for r in results for row in r["history"]])
    return out
