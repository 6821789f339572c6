"""The one evaluation pipeline: designs in, kernel runs, metrics out.

    evaluator = Evaluator(vehicle, steps, components)
    table = evaluator.evaluate(topologies, topology_index, sizes)        # one row per design
    frame, row = evaluator.trace(topology, sizes_of_one_design)          # its per-second signals

Every consumer (the optimisation problem, ``bench``, ``range``, the sensitivity analysis, the report)
goes through it. With ``marks`` (step counts at cycle boundaries) one kernel run also snapshots the states
at those steps (``KernelRun.snap_totals`` and ``snaps``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from topsize.components.component_set import ComponentSet
from topsize.components.registry import COMPONENTS
from topsize.controllers.energy_management import ENERGY_MANAGEMENT
from topsize.controllers.registry import CONTROLLERS
from topsize.errors import TopsizeError
from topsize.kernels import cycle as codegen
from topsize.kernels.headroom import call_with_headroom
from topsize.simulate.metrics import metrics_table, static_table
from topsize.simulate.prepare import TopologyBatch, prepare_designs, prepare_topology
from topsize.simulate.road import Common, CycleSteps, RoadTable, Totals
from topsize.topologies import Topology


@dataclass(frozen=True, eq=False)
class KernelRun:
    """What a kernel returned for one topology batch."""

    batch: TopologyBatch
    status: np.ndarray                 # (n, 3): failure code, failing step or -1, steps simulated
    totals: np.ndarray                 # (n, len(Totals))
    finals: dict[str, np.ndarray]      # role -> (n, len(State))
    roles: dict[str, str]              # role -> placeholder
    trace: dict[str, np.ndarray] | None = None
    snap_totals: np.ndarray | None = None        # (n, k, len(Totals))
    snaps: dict[str, np.ndarray] | None = None   # role -> (n, k, len(State))


"""How hybrids split their power: each topology's rule-based controller, ECMS or dynamic programming."""


def splits_power(topology: Topology) -> bool:
    """Whether ``topology`` has energy management to choose (a power split between two sources, so
    that ``ecms`` and ``dp`` mean something); a topology without one always runs its rule."""
    return codegen.split_state(codegen.arrangement_of(topology)) is not None


def check_controller(controller: str | None, topologies: list[Topology], where: str) -> None:
    """Refuse ``ecms`` or ``dp`` for topologies none of which splits its power (it would change nothing)."""
    if controller in (None, "rule") or any(splits_power(t) for t in topologies):
        return
    names = ", ".join(t.name for t in topologies)
    subject = f"the topology {names} has no" if len(topologies) == 1 else f"none of the topologies {names} has"
    raise TopsizeError(f"{where} {controller}: {subject} energy management to choose (nothing splits its power "
                       f"between two sources, so {controller} would change nothing); ecms and dp apply to hybrids such "
                       f"as series-phev, parallel-hev or power-split. Drop the option, or allow a hybrid.")


class Evaluator:
    """Simulates designs of any topologies on one vehicle and cycle.

    ``controller`` overrides every hybrid topology's energy management (``rule``, ``ecms``, ``dp``; None:
    each topology's own); a topology with nothing to split always runs its rule. ``road``: the vehicle's
    table on ``steps``, when the caller already built it (:meth:`RoadTable.build`)."""

    def __init__(self, vehicle, steps: CycleSteps, components: ComponentSet, controller: str | None = None,
                 road: RoadTable | None = None):
        if controller is not None and controller not in ENERGY_MANAGEMENT:
            raise ValueError(f"controller must be one of {ENERGY_MANAGEMENT}, got {controller!r}")
        self.vehicle = vehicle
        self.steps = steps
        self.components = components
        self.controller = controller
        self.road = road if road is not None else RoadTable.build(vehicle, steps, components.transmission)

    def management(self, topology: Topology) -> str:
        """The energy management ``topology`` runs with here."""
        mode = self.controller or topology.energy_management
        if mode != "rule" and codegen.split_state(codegen.arrangement_of(topology)) is None:
            return "rule"
        return mode

    def prepare(self, topologies: list[Topology], topology_index, sizes) -> list[TopologyBatch]:
        return prepare_designs(topologies, topology_index, sizes, self.vehicle, self.components, self.steps)

    def run(self, batch: TopologyBatch, record: bool = False, marks: np.ndarray | None = None,
            targets: np.ndarray | None = None) -> KernelRun:
        """Call the topology's compiled kernel on its designs; ``targets`` (optimal energy management only)
        sets each design's end charge (NaN: the default of its topology)."""
        kernel = codegen.kernel_for(batch.topology)
        mode = self.management(batch.topology)
        arrangement = codegen.arrangement_of(batch.topology)
        roles = {role: placeholder for role, placeholder, _ in arrangement.roles}
        n, n_steps = batch.n, self.steps.n_steps
        if record and n != 1:
            raise ValueError("a trace is recorded for one design at a time")
        marks = np.zeros(0, dtype=np.int64) if marks is None else np.ascontiguousarray(marks, dtype=np.int64)
        specs = {role: COMPONENTS[getattr(batch.topology, placeholder)] for role, placeholder in roles.items()}
        recs = [np.ascontiguousarray(batch.placed[roles[role]].record) for role in roles]
        status = np.zeros((n, 3), dtype=np.int64)
        totals = np.zeros((n, len(Totals._fields)))
        finals = {role: np.zeros((n, len(spec.state._fields))) for role, spec in specs.items()}
        rows = n_steps if record else 1
        trace_common = np.full((rows, len(Common._fields)), np.nan)
        controller_fields = (CONTROLLERS[batch.topology.controller].state._fields if mode == "rule"
                             else codegen.OPTIMAL_TRACE)
        trace_controller = np.full((rows, len(controller_fields)), np.nan)
        traces = {role: np.full((rows, len(spec.trace_columns())), np.nan) for role, spec in specs.items()}
        snap_totals = np.zeros((n, marks.size, len(Totals._fields)))
        snaps = {role: np.zeros((n, marks.size, len(spec.state._fields))) for role, spec in specs.items()}
        road = self.road
        mass = np.ascontiguousarray(np.asarray(batch.mass_kg["mass_kg"], dtype=float))
        args = (road.speed, road.accel, road.force_fixed, road.force_per_kg, road.base_gear, road.vehicle, mass, *recs,
                np.ascontiguousarray(batch.controller), status, totals, *finals.values(), record, trace_common,
                trace_controller, *traces.values(), marks, snap_totals, *snaps.values())
        if mode == "rule":
            call_with_headroom(kernel.run_batch_full if record else kernel.run_batch_marked if marks.size
                               else kernel.run_batch, *args)
        else:
            settings = self.components.controllers
            targets = np.full(n, np.nan) if targets is None else np.ascontiguousarray(targets, dtype=float)
            call_with_headroom(kernel.run_batch_optimal, *args, codegen.DP if mode == "dp" else codegen.ECMS,
                               not batch.topology.plug_in, targets,
                               settings.dp.commands if mode == "dp" else settings.ecms.commands,
                               settings.dp.levels, settings.ecms.factor_max, settings.ecms.iterations)
        trace = None
        if record:
            trace = {"common": trace_common, "controller": trace_controller, **traces}
        return KernelRun(batch, status, totals, finals, roles, trace, snap_totals if marks.size else None,
                         snaps if marks.size else None)

    def evaluate(self, topologies: list[Topology], topology_index, sizes) -> pd.DataFrame:
        """Every metric of every design, in input order."""
        batches = self.prepare(topologies, topology_index, sizes)
        return self.evaluate_batches(batches, len(np.asarray(topology_index)))

    def evaluate_batches(self, batches: list[TopologyBatch], n: int) -> pd.DataFrame:
        parts = [metrics_table(self.run(batch), self.steps.distance_m, self.components) for batch in batches]
        return _in_order(parts, [b.rows for b in batches], n)

    def statics(self, topologies: list[Topology], topology_index, sizes) -> pd.DataFrame:
        """What needs no simulation: topology, mass breakdown, cost, realised sizes."""
        batches = self.prepare(topologies, topology_index, sizes)
        return _in_order([static_table(b) for b in batches], [b.rows for b in batches], len(np.asarray(topology_index)))

    def trace(self, topology: Topology, sizes) -> tuple[pd.DataFrame, pd.Series]:
        """Per-second signals of one design (up to and including a failing step) and its metrics."""
        batch = prepare_topology(topology, np.asarray(sizes, dtype=float).reshape(1, -1), np.zeros(1, dtype=np.int64),
                                 self.vehicle, self.components, self.steps)
        run = self.run(batch, record=True)
        columns = {"time_s": np.arange(self.steps.n_steps, dtype=float) + 1.0,
                   "speed_mps": self.steps.speed_mps, "accel_mps2": self.steps.accel_mps2}
        for j, name in enumerate(Common._fields):
            columns[name] = run.trace["common"][:, j]
        fields = (CONTROLLERS[topology.controller].state._fields if self.management(topology) == "rule"
                  else codegen.OPTIMAL_TRACE)
        for j, name in enumerate(fields):
            columns[f"controller_{name}"] = run.trace["controller"][:, j]
        for role, placeholder in run.roles.items():
            spec = COMPONENTS[getattr(topology, placeholder)]
            for j, name in enumerate(spec.trace_columns()):
                columns[name] = run.trace[role][:, j]
        frame = pd.DataFrame(columns)
        fail_step = int(run.status[0, 1])
        if fail_step >= 0:
            frame = frame.iloc[: fail_step + 1]
        return frame, metrics_table(run, self.steps.distance_m, self.components).iloc[0]


def _in_order(parts: list[pd.DataFrame], rows: list[np.ndarray], n: int) -> pd.DataFrame:
    if not parts:
        return pd.DataFrame()
    order = np.concatenate(rows)
    table = pd.concat(parts, ignore_index=True)
    position = np.empty(n, dtype=np.int64)
    position[order] = np.arange(order.size)
    return table.iloc[position].reset_index(drop=True)
