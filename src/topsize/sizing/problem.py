"""The powertrain design problem: decision vectors in, simulated objectives and constraints out.

Decision vector (equation 4-13, Table 17)::

    X = [converter 1, storage 1, converter 2, storage 2, variant]

the four size genes on the normalised integer scale 1..100 (Tables 18, 20) and the variant an index
into the allowed topologies. Genes of placeholders a topology leaves empty are set to 1 (the thesis's
``conditionIndividual``) so that equal designs are equal vectors. Each batch of genes goes through the
one evaluation pipeline (:class:`topsize.simulate.Evaluator`); designs outside the mass window or the
cost limit are ruled out before simulation, as the thesis's ``runModel`` does (Appendix F). When a constraint
or an objective needs them, the full-load performance figures (:mod:`topsize.performance`) come next, and a
design that misses a performance limit is ruled out before the cycle too (its figures are kept).
:class:`JournalledProblem` adds resume: it answers batches a journal holds and journals the rest; it
describes the designs the journal holds from their journalled metrics, without simulating them again.
``splitter`` (:class:`topsize.execution.batches.SplitBatches`) spreads a large batch over workers.
``counts`` (:class:`topsize.sizing.counts.SimulationCount`) says how many designs this process ruled out,
simulated and read from a longer increment.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from topsize.components import COMPONENTS, MASS_PARTS, sized
from topsize.components.component_set import ComponentSet
from topsize.components.scale import SCALE_MAX
from topsize.errors import TopsizeError
from topsize.execution.messages import send
from topsize.lifecycle.columns import ColumnTable, lifecycle_units
from topsize.objectives import PERFORMANCE_COLUMNS, Constraints, Objective, objective_matrix
from topsize.optimise.problem import Evaluation
from topsize.performance.full_load import Manoeuvres, PerformanceEvaluator
from topsize.performance.settings import PerformanceSettings
from topsize.simulate.evaluate import Evaluator
from topsize.simulate.metrics import metric_columns, metrics_table, static_columns
from topsize.simulate.road import CycleSteps
from topsize.sizing.counts import SimulationCount
from topsize.sizing.design import Design
from topsize.store.journal import CaseJournal, gene_key
from topsize.topologies import PLACEHOLDERS, Topology
from topsize.vehicle import Vehicle
from topsize.store.atomic import json_value

N_SIZE_GENES = len(PLACEHOLDERS)
UNUSED_GENE = 1


class PowertrainProblem:
    """Implements :class:`topsize.optimise.BatchProblem` for one vehicle, cycle and topology set;
    ``energy_management`` (the config's ``controller`` field: ``rule``, ``ecms``, ``dp``) overrides every
    hybrid's mode, None keeps each topology's own."""

    def __init__(self, vehicle: Vehicle, steps: CycleSteps, topologies: list[Topology], objectives: list[Objective],
                 constraints: Constraints, components: ComponentSet, energy_management: str | None = None,
                 performance: PerformanceSettings | None = None):
        if not topologies:
            raise TopsizeError("topologies: the list is empty; name at least one topology.")
        if not objectives:
            raise TopsizeError("objectives: the list is empty; name at least one objective (e.g. wtw_co2).")
        names = [t.name for t in topologies]
        if len(set(names)) != len(names):
            raise TopsizeError(f"topologies: two allowed topologies share a name ({', '.join(names)}); rename one.")
        self.vehicle = vehicle
        self.steps = steps
        self.topologies = list(topologies)
        self.objectives = list(objectives)
        self.constraints = constraints
        self.components = components
        self.splitter = None   # e.g. topsize.execution.batches.SplitBatches: large batches on many workers
        # (IncrementShare, this problem's repeats): a study chain's shorter increments read from longer ones
        self.share = None
        self.counts = SimulationCount()
        self.n_obj = len(objectives)
        # the life-cycle columns are built for a batch only when an objective ranks by one or the metrics are kept
        self._ranks_by_lifecycle = any(o.metric in lifecycle_units(MASS_PARTS) for o in self.objectives)
        self._used = np.array([[sized(c) for c in t.gene_components()] for t in self.topologies])
        # values each topology's gene takes: 100 on the scale, a catalogue's parts or module counts
        self._count = np.array([[components.gene_count(c) if sized(c) else UNUSED_GENE for c in t.gene_components()]
                                for t in self.topologies], dtype=np.int64)
        self.lower = np.array([1] * N_SIZE_GENES + [0], dtype=np.int64)
        widest = np.where(self._used, self._count, 0).max(axis=0)        # a gene no topology uses keeps 1..100
        self.upper = np.array([*np.where(widest > 0, widest, SCALE_MAX), len(self.topologies) - 1], dtype=np.int64)
        self.evaluator = Evaluator(vehicle, steps, components, energy_management)
        self.performance = self._performance_evaluator(performance or PerformanceSettings())

    def _performance_evaluator(self, settings: PerformanceSettings) -> PerformanceEvaluator | None:
        """The performance stage, when a constraint, an objective or the settings ask for its figures."""
        wanted = settings.metrics or self.constraints.needs_performance or any(
            o.metric in PERFORMANCE_COLUMNS for o in self.objectives)
        if not wanted:
            return None
        speeds = [settings.grade_speed_kmh]
        if self.constraints.grade_min is not None and self.constraints.grade_min[0] != settings.grade_speed_kmh:
            speeds.append(self.constraints.grade_min[0])
        return PerformanceEvaluator(self.vehicle, self.components, settings, Manoeuvres(grade_speeds_kmh=tuple(speeds)))

    def canonicalise(self, genes: np.ndarray) -> np.ndarray:
        """Set the genes of empty placeholders to 1. A gene beyond its topology's catalogue (another
        topology's component shares the gene and takes more values) folds back onto the catalogue,
        ``ceil(g count / upper)``, so that uniform draws stay uniform over its parts."""
        genes = np.array(genes, dtype=np.int64, copy=True)
        rows = genes[:, N_SIZE_GENES]
        used = self._used[rows]
        count = self._count[rows]
        size_genes = genes[:, :N_SIZE_GENES]
        folded = np.where(size_genes > count, -((-size_genes * count) // self.upper[:N_SIZE_GENES]), size_genes)
        genes[:, :N_SIZE_GENES] = np.where(used, folded, UNUSED_GENE)
        return genes

    def gene_count(self, topology: int, column: int) -> int:
        """How many values gene ``column`` takes for topology ``topology`` (1 when its placeholder is empty)."""
        return int(self._count[topology, column])

    def physical_sizes(self, genes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(topology index, placeholder sizes in physical units, NaN where empty)."""
        genes = np.asarray(genes, dtype=np.int64)
        index = genes[:, N_SIZE_GENES]
        sizes = np.full((len(genes), N_SIZE_GENES), np.nan)
        for t, topology in enumerate(self.topologies):
            rows = index == t
            for column, component in enumerate(topology.gene_components()):
                if sized(component):
                    sizes[rows, column] = self.components.sizes_of_genes(component, genes[rows, column])
        return index, sizes

    def metrics(self, genes: np.ndarray, journalled: dict[tuple[int, ...], dict] | None = None) -> pd.DataFrame:
        """The full metrics table of designs, with the performance figures when the problem computes them.
        Each design is simulated, unless ``journalled`` (journal rows by gene key, :func:`journal_frame`)
        holds it as simulated and feasible (violation 0: a ruled-out design's row lacks the cycle's
        metrics, or carries the constraint's reason): its row is read in the simulated table's columns
        and dtypes (the numeric ones of a kernel run of no design), the values a second simulation gives."""
        genes = np.asarray(genes, dtype=np.int64)
        keys = gene_key(genes)
        known = {key: row for key, row in (journalled or {}).items() if row["violation"] == 0}
        index, sizes = self.physical_sizes(genes)
        batches = self.evaluator.prepare(self.topologies, index, sizes)
        found = [[known.get(keys[r]) for r in b.rows] for b in batches]
        parts = [self._cycle_metrics(b, rows) for b, rows in zip(batches, found)]
        order = np.concatenate([b.rows for b in batches])
        table = pd.concat(parts, ignore_index=True).iloc[np.argsort(order)].reset_index(drop=True)
        if self.performance is None:
            return table
        figures = pd.concat([self._figures(b, rows).set_axis(b.rows) for b, rows in zip(batches, found)]).sort_index()
        return pd.concat([table, figures.reset_index(drop=True)], axis=1)

    def _cycle_metrics(self, batch, rows: list[dict | None]) -> pd.DataFrame:
        """The batch's cycle metrics in its order: its designs without a journal row simulated, the others read."""
        missing = np.array([i for i, row in enumerate(rows) if row is None], dtype=np.int64)
        run = self._simulate(batch if missing.size == batch.n else batch.take(missing))
        simulated = metrics_table(run, self.steps.distance_m, self.components)
        if missing.size == batch.n:
            return simulated
        read = pd.DataFrame([row for row in rows if row is not None])[list(simulated.columns)]
        # numbers and flags as simulated (a journal's row may have been widened by a batch's ruled-out rows);
        # text columns are inferred from the values, as for a simulated table (a table of no design has none)
        read = read.astype({c: t for c, t in simulated.dtypes.items() if t.kind in "biuf"})
        if not missing.size:
            return read
        local = np.concatenate([missing, [i for i, row in enumerate(rows) if row is not None]])
        return pd.concat([simulated, read], ignore_index=True).iloc[np.argsort(local)].reset_index(drop=True)

    def _figures(self, batch, rows: list[dict | None]) -> pd.DataFrame:
        """The batch's performance figures in its order: computed for designs without a journal row, read for the others."""
        missing = np.array([i for i, row in enumerate(rows) if row is None], dtype=np.int64)
        if missing.size == batch.n:
            return self.performance.table(batch)
        figures = self._computed_figures(batch, missing)
        read = [i for i, row in enumerate(rows) if row is not None]
        figures.iloc[read] = np.array([[rows[i][c] for c in figures.columns] for i in read], dtype=float)
        return figures

    def _computed_figures(self, batch, local: np.ndarray) -> pd.DataFrame:
        """The performance figures of the batch's designs at positions ``local``, NaN for the others."""
        figures = pd.DataFrame(np.nan, index=np.arange(batch.n), columns=self.performance.manoeuvres.columns())
        if local.size:
            figures.iloc[local] = self.performance.table(batch.take(local)).to_numpy()
        return figures

    def statics(self, genes: np.ndarray) -> pd.DataFrame:
        """Mass breakdown, cost and realised sizes, without simulating."""
        index, sizes = self.physical_sizes(genes)
        return self.evaluator.statics(self.topologies, index, sizes)

    def evaluate(self, genes: np.ndarray) -> Evaluation:
        """Objectives and violations; designs that break a static constraint are not simulated."""
        return self.evaluate_with_metrics(genes, keep_metrics=False)[0]

    def evaluate_with_metrics(self, genes: np.ndarray, keep_metrics: bool = True) -> tuple[Evaluation, pd.DataFrame | None]:
        """:meth:`evaluate` plus every metric of every design (what is known without simulation where a
        design was ruled out); with ``keep_metrics`` false only the evaluation is built."""
        evaluation, metrics = self.evaluate_columns(genes, keep_metrics)
        return evaluation, pd.DataFrame(metrics) if isinstance(metrics, dict) else metrics

    def evaluate_columns(self, genes: np.ndarray, keep_metrics: bool = True) -> tuple[Evaluation, dict | pd.DataFrame | None]:
        """:meth:`evaluate_with_metrics` with the metrics as NumPy columns by name (a frame when the batch
        was spread over workers), for a caller that reads them by column, such as the journal."""
        genes = np.asarray(genes, dtype=np.int64)
        if self.splitter is not None:
            evaluated = self.splitter(self, genes, keep_metrics)
        else:
            evaluated = self._evaluate_columns(genes, keep_metrics)
        send({"kind": "designs", "count": len(genes)})   # progress, for a run that listens
        return evaluated

    def evaluate_here(self, genes: np.ndarray, keep_metrics: bool = True) -> tuple[Evaluation, pd.DataFrame | None]:
        """:meth:`evaluate_with_metrics` in this process."""
        evaluation, columns = self._evaluate_columns(genes, keep_metrics)
        return evaluation, None if columns is None else pd.DataFrame(columns)

    def _evaluate_columns(self, genes: np.ndarray, keep_metrics: bool) -> tuple[Evaluation, dict | None]:
        genes = np.asarray(genes, dtype=np.int64)
        n = len(genes)
        index, sizes = self.physical_sizes(genes)
        objectives = np.full((n, self.n_obj), np.nan)
        violation = np.zeros(n)
        reason = np.full(n, "", dtype=object)
        parts = []
        for batch in self.evaluator.prepare(self.topologies, index, sizes):
            v, why = self.constraints.static_violation(batch.mass_kg["mass_kg"], batch.cost_usd)
            violation[batch.rows], reason[batch.rows] = v, why
            figures = self._performance(batch, v, violation, reason)
            v = violation[batch.rows]
            run = np.flatnonzero(v == 0)
            skipped = np.flatnonzero(v > 0)
            self.counts.add_ruled_out(skipped.size)
            if keep_metrics and skipped.size:
                part = batch.take(skipped)
                parts.append((part.rows, _with(static_columns(part), figures, skipped)))
            if run.size:
                part = batch.take(run)
                columns = _with(self._cycle_columns(part, genes[part.rows], keep_metrics or self._ranks_by_lifecycle),
                                figures, run)
                self._score(part.rows, ColumnTable(columns, part.n), objectives, violation, reason)
                if keep_metrics:
                    parts.append((part.rows, columns))
        evaluation = Evaluation(objectives, violation, reason)
        if not keep_metrics:
            return evaluation, None
        return evaluation, {**stacked(parts, n), "feasible": violation == 0, "reason": reason}

    def _cycle_columns(self, part, genes: np.ndarray, lifecycle: bool) -> dict[str, np.ndarray]:
        """The cycle metrics of the designs of ``part`` (their ``genes``): simulated, or, with a ``share``
        (:mod:`topsize.sizing.shared_increments`), read from a longer increment's snapshots where it holds them;
        the designs simulated here are marked for the shorter increments to come."""
        if self.share is None or self.evaluator.management(part.topology) != "rule":
            return metric_columns(self._simulate(part), self.steps.distance_m, self.components, lifecycle=lifecycle)
        share, repeat = self.share
        pieces, found = [], np.zeros(part.n, dtype=bool)
        shared = share.found(repeat, genes)
        if shared is not None:
            positions, run = shared
            self.counts.add_shared(run.status)
            pieces.append((positions, metric_columns(run, self.steps.distance_m, self.components, lifecycle=lifecycle)))
            found[positions] = True
        missing = np.flatnonzero(~found)
        if missing.size:
            simulated = part if missing.size == part.n else part.take(missing)
            shorter, marks = share.marks(repeat)
            run = self._simulate(simulated, marks=marks if shorter else None)
            if shorter:
                share.keep(genes[missing], run, shorter, marks)
            pieces.append((missing, metric_columns(run, self.steps.distance_m, self.components, lifecycle=lifecycle)))
        if len(pieces) == 1 and pieces[0][0].size == part.n and (pieces[0][0] == np.arange(part.n)).all():
            return pieces[0][1]
        return stacked(pieces, part.n)

    def _simulate(self, batch, marks: np.ndarray | None = None):
        """The cycle kernel's run of the batch (:meth:`topsize.simulate.Evaluator.run`), counted."""
        run = self.evaluator.run(batch, marks=marks)
        self.counts.add_simulated(run.status)
        return run

    def _performance(self, batch, static_v: np.ndarray, violation: np.ndarray, reason: np.ndarray) -> pd.DataFrame | None:
        """The performance figures of the batch's designs that meet the static limits (NaN for the others),
        their performance violations written into ``violation`` and ``reason``."""
        if self.performance is None:
            return None
        local = np.flatnonzero(static_v == 0)
        figures = self._computed_figures(batch, local)
        if local.size:
            v, why = self.constraints.performance_violation(figures.iloc[local])
            missed = v > 0
            violation[batch.rows[local[missed]]] = v[missed]
            reason[batch.rows[local[missed]]] = why[missed]
        return figures

    def _score(self, rows: np.ndarray, table: ColumnTable, objectives, violation, reason) -> None:
        feasible = table["feasible"]
        values = objective_matrix(table, self.objectives)
        objectives[rows] = values
        violation[rows[~feasible]] = np.inf
        reason[rows[~feasible]] = table["reason"][~feasible]
        undefined = feasible & ~np.isfinite(values).all(axis=1)
        if undefined.any():
            # e.g. the state of health of a topology without an ageing battery
            violation[rows[undefined]] = np.inf
            metrics = [o.metric for o in self.objectives]
            reason[rows[undefined]] = [
                f"objective {', '.join(m for m, v in zip(metrics, row) if not np.isfinite(v))} is not defined for {t}"
                for row, t in zip(values[undefined], table["topology"][undefined])]

    def describe(self, genes: np.ndarray) -> list[Design]:
        """The record of each design (:class:`~topsize.sizing.design.Design`): topology (its name, and its
        variant number as the topology declares it, README's table), genes (the last one the topology's
        place in the allowed list), physical sizes by size key, and every metric."""
        genes = np.asarray(genes, dtype=np.int64).reshape(-1, N_SIZE_GENES + 1)
        return self.records(genes, self.metrics(genes))

    def records(self, genes: np.ndarray, table: pd.DataFrame) -> list[Design]:
        """:meth:`describe` of designs whose metrics ``table`` (:meth:`metrics`) is known."""
        genes = np.asarray(genes, dtype=np.int64).reshape(-1, N_SIZE_GENES + 1)
        index, _ = self.physical_sizes(genes)
        records = []
        for row in range(len(genes)):
            topology = self.topologies[index[row]]
            named = {COMPONENTS[c].size.key: float(table.iloc[row][COMPONENTS[c].size.key])
                     for c in topology.gene_components() if sized(c)}
            metrics = {k: json_value(v) for k, v in table.iloc[row].items()}
            records.append(Design(topology.name, topology.variant, tuple(int(g) for g in genes[row]), named, metrics))
        return records


class JournalledProblem:
    """A problem whose batches are journalled: a batch the journal already holds is answered from it
    (resume), every other batch is simulated and journalled with all its metrics."""

    def __init__(self, problem: PowertrainProblem, journal: CaseJournal):
        self.problem = problem
        self.journal = journal

    def __getattr__(self, name):
        return getattr(self.problem, name)

    def evaluate(self, genes: np.ndarray) -> Evaluation:
        genes = np.asarray(genes, dtype=np.int64)
        stored = self.journal.stored()
        keys = gene_key(genes)
        if all(key in stored for key in keys):
            rows = [stored[key] for key in keys]
            n_obj = self.problem.n_obj
            objectives = np.array([[row[f"objective_{j}"] for j in range(n_obj)] for row in rows], dtype=float)
            violation = np.array([row["violation"] for row in rows], dtype=float)
            reason = np.array([row["reason"] for row in rows], dtype=object)
            return Evaluation(objectives.reshape(len(rows), n_obj), violation, reason)
        evaluation, metrics = self.problem.evaluate_columns(genes)
        self.journal.append(journal_frame(genes, evaluation, metrics))
        return evaluation

    def metrics(self, genes: np.ndarray) -> pd.DataFrame:
        """:meth:`PowertrainProblem.metrics`, the designs the journal holds read from it, not simulated again."""
        genes = np.asarray(genes, dtype=np.int64)
        return self.problem.metrics(genes, self.journal.rows(genes))

    def describe(self, genes: np.ndarray) -> list[Design]:
        """:meth:`PowertrainProblem.describe`, the designs the journal holds read from it, not simulated again."""
        genes = np.asarray(genes, dtype=np.int64).reshape(-1, N_SIZE_GENES + 1)
        return self.problem.records(genes, self.metrics(genes))


def _with(columns: dict[str, np.ndarray], figures: pd.DataFrame | None, local: np.ndarray) -> dict[str, np.ndarray]:
    """``columns`` with the performance figures of designs ``local`` of its batch, when there are figures."""
    if figures is None:
        return columns
    chosen = figures.iloc[local]
    return {**columns, **{name: chosen[name].to_numpy() for name in chosen.columns}}


def stacked(parts: list[tuple[np.ndarray, dict[str, np.ndarray]]], n: int) -> dict[str, np.ndarray]:
    """One table of ``n`` rows from parts (the rows each holds, its columns), as ``pandas.concat`` of their
    frames sorted by row would give it: the columns in the order they first appear; a column a part lacks
    is NaN there (numbers become floats, anything else objects)."""
    names = list(dict.fromkeys(name for _, columns in parts for name in columns))
    table = {}
    for name in names:
        present = [columns[name] for _, columns in parts if name in columns]
        if len(present) == len(parts):
            dtype = np.result_type(*present) if all(v.dtype != object for v in present) else object
        else:
            dtype = np.float64 if all(v.dtype.kind in "iuf" for v in present) else object
        values = np.full(n, np.nan, dtype=dtype) if len(present) < len(parts) else np.empty(n, dtype=dtype)
        for rows, columns in parts:
            if name in columns:
                values[rows] = columns[name]
        table[name] = values
    return table




def journal_frame(genes: np.ndarray, evaluation: Evaluation, metrics: dict | pd.DataFrame) -> pd.DataFrame:
    """One batch as the journal stores it: genes, objectives, violation, the metrics (columns by name, or a
    frame), then the reason."""
    columns = {f"gene_{j}": genes[:, j] for j in range(genes.shape[1])}
    columns.update({f"objective_{j}": evaluation.objectives[:, j] for j in range(evaluation.objectives.shape[1])})
    columns["violation"] = evaluation.violation
    columns.update({name: np.asarray(metrics[name]) for name in metrics if name != "reason"})
    columns["reason"] = np.array([str(r) for r in evaluation.reason], dtype=object)
    return pd.DataFrame(columns)
