"""One specialised, compiled kernel per topology, generated from its declaration.

The kernel of a topology is its arrangement's junction template (:mod:`topsize.simulate.junctions`)
with the roles bound to the topology's component modules and controller, plus a generated outer loop
over designs and steps. Its source ends in the digest of every module it depends on
(:mod:`topsize.kernels.digest`) and is kept in the kernel cache (:mod:`topsize.kernels.cache`) by the
one loader (:mod:`topsize.kernels.loader`), so numba's on-disk cache serves it on the next run and any change
to a component, controller or template makes a new kernel. Dead branches disappear: a conventional vehicle's
kernel knows nothing of batteries.

Kernel signature (all arrays C-contiguous)::

    run_batch(speed, accel, force_fixed, force_per_kg, base_gear, vehicle, mass_kg,
              rec_<ROLE>..., rec_controller,
              status (n, 3): failure code, failing step (-1), steps simulated,
              totals (n, len(Totals)), final_<ROLE> (n, len(State)) ...,
              record, trace_common (steps, len(Common)), trace_controller (steps, len(controller State)),
              trace_<ROLE> (steps, len(Flow) + traced state) ...,
              marks (k,) step counts, snap_totals (n, k, len(Totals)), snap_<ROLE> (n, k, len(State)) ...)

``run_batch`` writes neither the trace nor the snapshots (``record`` and ``marks`` are not read);
``run_batch_marked``, with the same arguments, the snapshots alone (a study's longer increment for its shorter
ones); ``run_batch_full`` the trace when ``record`` and the snapshots. ``marks``
are step counts (cycle boundaries, ascending) after which the running totals and every state are copied
into the ``snap_*`` arrays: one simulation over N repeats of a cycle gives every shorter increment's
results too.
"""

from __future__ import annotations

from types import ModuleType

from topsize.components.registry import COMPONENTS
from topsize.controllers.base import Chosen
from topsize.controllers.registry import CONTROLLERS
from topsize.kernels import loader
from topsize.kernels.digest import sources_line
from topsize.kernels.generate import (copy_fields, design_records, header, role_arguments, role_bindings,
                                      template_body, valid_source)
from topsize.simulate.junctions import Arrangement, arrangement_of
from topsize.simulate.road import FAILURES, Common, Totals

KIND = "cycle"
JUNCTIONS = "topsize.simulate.junctions"
SHARED_TEMPLATES = ("torque_bus", "dc_bus")
FAIL_STRIDE = 100
"""A failure code is ``FAIL_STRIDE * (role position + 1) + the component's own code``."""


def identity(topology) -> str:
    """The name of the kernel's folder: its arrangement, the components of its roles and its controller."""
    arrangement = arrangement_of(topology)
    return "-".join((arrangement.name, *role_bindings(topology, arrangement).values(), topology.controller))


def kernel_of(topology) -> loader.Kernel:
    """The generated (not yet written or imported) cycle kernel of ``topology``."""
    arrangement = arrangement_of(topology)
    source = kernel_source(topology, arrangement, role_bindings(topology, arrangement))
    return loader.Kernel.of(KIND, identity(topology), f"topsize_{KIND}_{arrangement.name}", source)


def kernel_for(topology) -> ModuleType:
    """The compiled kernel module of ``topology`` (generated and imported once per process)."""
    return loader.load(KIND, identity(topology), lambda: kernel_of(topology))


def failure_reason(topology, code: int) -> str:
    """The reason behind a kernel's failure code for ``topology``."""
    if code in FAILURES:
        return FAILURES[code]
    arrangement = arrangement_of(topology)
    role = arrangement.role_names[code // FAIL_STRIDE - 1]
    spec = COMPONENTS[role_bindings(topology, arrangement)[role]]
    local = code % FAIL_STRIDE
    return spec.failures[local - 1] if 0 < local <= len(spec.failures) else f"{spec.label}: failure {local}"


def kernel_source(topology, arrangement: Arrangement, bindings: dict[str, str]) -> str:
    """The generated module's text: header, bound roles, templates, outer loop."""
    lines = [
        *header(__name__, f"the arrangement '{arrangement.name}' with "
                f"{', '.join(f'{r}={c}' for r, c in bindings.items())} and the controller '{topology.controller}'"),
        "import numpy as np",
        "from topsize.components.base import compiled, entry, inlined",
        "from topsize.controllers.base import Chosen, Command, Observation",
        "from topsize.simulate.road import INVALID, Common, Road, Totals, accumulate, road_at",
    ]
    for position, (role, component) in enumerate(bindings.items()):
        module = COMPONENTS[component].module
        lines.append(f"import {module.__name__} as {role}")
        lines.append(f"FAIL_{role} = {FAIL_STRIDE * (position + 1)}")
    lines += arrangement.index_lines()
    lines.append(f"import {CONTROLLERS[topology.controller].module.__name__} as CONTROLLER")
    state = split_state(arrangement)
    if state is not None:
        role = arrangement.role_names[state]
        lines.append(f"import {COMPONENTS[bindings[role]].module.__name__} as STATE_STORE")
    lines.append(valid_source(arrangement))
    for name in (*SHARED_TEMPLATES, arrangement.template, *(("optimal",) if state is not None else ())):
        lines.append(template_body(JUNCTIONS, name))
    lines.append(_bookkeepers(arrangement, bindings))
    lines.append(_outer_loop(arrangement, CONTROLLERS[topology.controller].state))
    if state is not None:
        lines.append(_optimal_loop(arrangement, state))
    # the sources the kernel calls into, so that any change to them gives a new kernel
    lines.append(sources_line("\n".join(lines)))
    return "\n".join(lines) + "\n"


def split_state(arrangement: Arrangement) -> int | None:
    """The role position whose charge an optimal energy management steers (None: nothing to split)."""
    return arrangement.steered_index


def _signature(arrangement: Arrangement) -> str:
    each = {prefix: role_arguments(prefix, arrangement) for prefix in ("rec", "final", "trace", "snap")}
    return (f"speed, accel, force_fixed, force_per_kg, base_gear, vehicle, mass_kg, {each['rec']}, rec_controller, "
            f"status, totals_out, {each['final']}, record, trace_common, trace_controller, {each['trace']}, marks, "
            f"snap_totals, {each['snap']}")


def _prologue(arrangement: Arrangement) -> str:
    """The first lines of a design's loop: records, initial states, validity."""
    roles = arrangement.role_names
    s_tuple = ", ".join(f"{r}.initial(r[{j}])" for j, r in enumerate(roles)) + ("," if len(roles) == 1 else "")
    return f"""    r = {design_records(arrangement)}
    s = ({s_tuple})
    veh = vehicle[0]
    fail = 0 if (mass_kg[i] > 0.0 and valid(r)) else INVALID
    totals = Totals(0.0, 0.0, 0.0)
    n_steps = speed.shape[0]
    t = 0
    m = 0"""


def _bookkeepers(arrangement: Arrangement, bindings: dict[str, str]) -> str:
    """Three inlined functions both outer loops call: ``record_step`` (a step's trace of the common signals
    and of every role's flow and traced state), ``snapshot`` (the totals and states at an increment's end) and
    ``finish`` (a design's status, totals and final states)."""
    roles = arrangement.role_names
    trace_lines = copy_fields("trace_common[t, {j}]", "common", Common._fields, 4)
    snap_lines = copy_fields("snap_totals[i, m, {j}]", "totals", Totals._fields, 4)
    final_lines = copy_fields("totals_out[i, {j}]", "totals", Totals._fields, 4)
    for j, role in enumerate(roles):
        spec = COMPONENTS[bindings[role]]
        flow = spec.flow._fields
        trace_lines += copy_fields(f"trace_{role}[t, {{j}}]", f"f[{j}]", flow, 4)
        trace_lines += [f"    trace_{role}[t, {len(flow) + m}] = s[{j}].{name}" for m, name in enumerate(spec.trace_state)]
        snap_lines += copy_fields(f"snap_{role}[i, m, {{j}}]", f"s[{j}]", spec.state._fields, 4)
        final_lines += copy_fields(f"final_{role}[i, {{j}}]", f"s[{j}]", spec.state._fields, 4)
    newline = chr(10)
    return f"""

# ---- generated bookkeeping, shared by the outer loops ----
@inlined
def record_step(t, common, f, s, trace_common, {role_arguments("trace", arrangement)}):
{newline.join(trace_lines)}


@inlined
def snapshot(i, m, totals, s, snap_totals, {role_arguments("snap", arrangement)}):
{newline.join(snap_lines)}


@inlined
def finish(i, fail, t, totals, s, status, totals_out, {role_arguments("final", arrangement)}):
    status[i, 0] = fail
    status[i, 1] = t - 1 if fail != 0 else -1
    status[i, 2] = t
{newline.join(final_lines)}
"""


def _bookkeeping(arrangement: Arrangement, controller_fields: tuple[str, ...], controller_value: str,
                 lean: bool = False, marked: bool = False) -> tuple[str, str]:
    """(the end of a step: totals, trace, increment snapshots; the end of a design), calling :func:`_bookkeepers`'
    functions. ``lean``: the totals alone, neither the trace nor the snapshots (the loop of :func:`_outer_loop`'s
    ``run_batch``); ``marked``: the totals and the snapshots, the next mark's step kept at hand (``run_batch_marked``)."""
    controller_lines = copy_fields("trace_controller[t, {j}]", controller_value, controller_fields, 12)
    if lean:
        step_end = """        totals = accumulate(totals, road, common)
        t += 1"""
    elif marked:
        step_end = f"""        totals = accumulate(totals, road, common)
        t += 1
        if t == next_mark:
            while m < marks.shape[0] and marks[m] == t and fail == 0:
                snapshot(i, m, totals, s, snap_totals, {role_arguments("snap", arrangement)})
                m += 1
            next_mark = marks[m] if m < marks.shape[0] else -1"""
    else:
        step_end = f"""        totals = accumulate(totals, road, common)
        if record:
{chr(10).join(controller_lines)}
            record_step(t, common, f, s, trace_common, {role_arguments("trace", arrangement)})
        t += 1
        while m < marks.shape[0] and marks[m] == t and fail == 0:
            snapshot(i, m, totals, s, snap_totals, {role_arguments("snap", arrangement)})
            m += 1"""
    design_end = f"    finish(i, fail, t, totals, s, status, totals_out, {role_arguments('final', arrangement)})"
    return step_end, design_end


def _outer_loop(arrangement: Arrangement, controller_state: type) -> str:
    """``run_batch`` (the totals and final states alone), ``run_batch_marked`` (also the snapshots at ``marks``)
    and ``run_batch_full`` (also the trace when ``record``), each with its own loop over steps, of which only the
    ones called are compiled;
    both take the same arguments. The lean loop exists because LLVM does not unswitch the loop on ``record``
    or ``marks``: the mere possibility of their stores costs about 15 % of a conventional vehicle's step."""
    args = _signature(arrangement)
    loops = []
    for suffix, lean, marked in (("", True, False), ("_marked", False, True), ("_full", False, False)):
        step_end, design_end = _bookkeeping(arrangement, controller_state._fields, "sc", lean, marked)
        loops.append(_rule_loop(args, arrangement, suffix, step_end, design_end, marked))
    return f'''
# ---- generated outer loops: the rule-based controller ----
# the junction's respond inlined into the loop over steps (1.3-2.1 times faster rule-based kernels than a call per
# step, the same bits); its compile cost on a first run, with the headroom frame and the kernels compiled side by
# side (topsize.kernels.headroom, .warm): 19.7-22.2 s against 16.4-20.9 s for the default optimise, every cache
# empty. The optimal loop, which tries several commands per step, keeps calling the compiled respond.
respond_inline = inlined(respond.py_func)
{"".join(loops)}'''


def _rule_loop(args: str, arrangement: Arrangement, suffix: str, step_end: str, design_end: str,
               marked: bool = False) -> str:
    """``run_batch<suffix>`` over the designs and its ``_design<suffix>`` over one design's steps."""
    first_mark = "\n    next_mark = marks[0] if marks.shape[0] > 0 else -1" if marked else ""
    return f'''

@entry
def run_batch{suffix}({args}):
    for i in range(mass_kg.shape[0]):
        _design{suffix}(i, {args})


@entry
def _design{suffix}(i, {args}):
{_prologue(arrangement)}{first_mark}
    rc = rec_controller[i]
    sc = CONTROLLER.initial(rc)
    while t < n_steps and fail == 0:
        road = road_at(t, speed, accel, force_fixed, force_per_kg, base_gear, veh, mass_kg[i])
        pre = demand(r, s, road)
        sc, cmd = CONTROLLER.command(rc, sc, observe(r, s, road, pre))
        s, f, common, fail = respond_inline(r, s, road, pre, cmd)
{step_end}
{design_end}
'''


OPTIMAL_TRACE = Chosen._fields
"""The trace columns of an optimal energy management (``controller_<name>``)."""
DP, ECMS = 2, 1


def _optimal_loop(arrangement: Arrangement, state: int) -> str:
    args = _signature(arrangement) + ", mode, sustain, targets, n_commands, n_levels, factor_max, iterations"
    roles = arrangement.role_names
    nominal = ", ".join(f"STATE_STORE.nominal(r[{j}], s[{j}])" if j == state else f"s[{j}]" for j in range(len(roles)))
    step_end, design_end = _bookkeeping(arrangement, OPTIMAL_TRACE, "chosen")
    return f'''
# ---- generated outer loop: optimal energy management (DP = {DP}, ECMS = {ECMS}) ----
@entry
def run_batch_optimal({args}):
    for i in range(mass_kg.shape[0]):
        _design_optimal(i, {args})


@entry
def _design_optimal(i, {args}):
{_prologue(arrangement)}
    cost = np.zeros((n_steps, n_commands))
    request = np.zeros((n_steps, n_commands))
    gear = np.full((n_steps, n_commands), -1.0)
    ok = np.zeros((n_steps, n_commands), dtype=np.bool_)
    if fail == 0:
        stage_table(r, ({nominal},), speed, accel, force_fixed, force_per_kg, base_gear, veh, mass_kg[i], cost,
                    request, gear, ok)
    r_state = r[{state}]
    lo, hi = STATE_STORE.level_bounds(r_state)
    level0 = STATE_STORE.observe(r_state, s[{state}])
    # the end charge: as given, else the start (charge sustaining) or the bottom of the window (a plug-in
    # depletes, then sustains there)
    target = targets[i] if np.isfinite(targets[i]) else (level0 if sustain else lo + 0.05 * (hi - lo))
    values = np.zeros((n_steps + 1, n_levels if mode == {DP} else 1))
    factor = 0.0
    reference = np.full(n_steps + 1, target)
    grid_lo, grid_hi = dp_grid(lo, hi, target, n_levels)
    if fail == 0 and mode == {DP}:
        dp_values(r_state, cost, request, ok, target, grid_lo, grid_hi, values)
    elif fail == 0:
        ecms_reference(level0, target, speed, reference)
        factor = ecms_factor(r_state, level0, target, reference, lo, hi, cost, request, ok, factor_max, iterations)
    scores = np.empty(n_commands)
    tried = np.empty(n_commands, dtype=np.bool_)
    while t < n_steps and fail == 0:
        road = road_at(t, speed, accel, force_fixed, force_per_kg, base_gear, veh, mass_kg[i])
        pre = demand(r, s, road)
        level = STATE_STORE.observe(r_state, s[{state}])
        if mode == {DP}:
            dp_scores(r_state, level, t, cost, request, ok, values, grid_lo, grid_hi, scores)
        else:
            ecms_scores(r_state, level, t, factor, reference, lo, hi, cost, request, ok, scores)
        tried[:] = False
        k = best_untried(scores, tried)
        first = k
        while True:
            c = candidate(r, s, road, pre, k, n_commands)
            s_k, f, common, fail = respond(r, s, road, pre, Command(c.branch_w, c.engine_on, gear[t, k]))
            tried[k] = True
            k_next = best_untried(scores, tried)
            if fail == 0 or k_next < 0:
                break
            k = k_next
        if fail != 0:
            # no command works at the real state: the best-scored one fails the step
            k = first
            c = candidate(r, s, road, pre, k, n_commands)
            s_k, f, common, fail = respond(r, s, road, pre, Command(c.branch_w, c.engine_on, gear[t, k]))
        s = s_k
        chosen = Chosen(float(k), factor)
{step_end}
{design_end}
'''
