"""Template: optimal energy management of a hybrid, inside the sizing loop (Mohan 2014, section 8.1).

Both methods work on any arrangement that has a split: its ``candidate`` commands (``n`` of them, e.g.
the bus source's power evenly over its range) and ``stage``, which evaluates one command on its own. The
state is the charge of one storage (the arrangement's ``steered`` role: a battery's SOC, an
ultracapacitor's or a flywheel's usable energy share); every other physics of a step is independent of it
given the command, so one *stage table* per design holds, for every step and command, the energy drawn
from the primary store (fuel, hydrogen, or the battery behind a DC/DC) and the power asked of the state
storage; the storage's own ``transit`` then gives the next charge from any charge (``transit_levels``: from
every charge of the DP's grid in one vectorised loop).

* Dynamic programming (Bellman; the deterministic DP of Sundström and Guzzella's generic DP function):
  cost-to-go ``J_t(x) = min_u [c_t(u) + J_t+1(x')]`` on a grid of charges, backwards from a terminal set
  ``x_N >= target``. A command that breaks a limit at charge ``x`` (current, power, window) is infeasible
  there; charges that cannot reach the target carry a large finite penalty (see :func:`dp_values`). The
  forward pass applies at the real state, each step, the command that minimises ``c + J``.
* ECMS (Paganelli et al.): each step the command that minimises ``c(u) + s P_storage(u)``, the storage's
  chemical (internal) power weighted by the equivalence factor ``s``, found per design by bisection so that
  the trip ends at the target charge.

The tables are evaluated at a nominal state; at the real state a command may still break a limit the table
could not see (a fuel cell's ramp, a battery's current at a lower SOC), so each step tries the commands in
the order of their scores and keeps the first the real step accepts.
"""

import numpy as np

from topsize.components.base import compiled, inlined
from topsize.simulate.road import road_at

# --- roles: bound by topsize.kernels.cycle for each topology ---
STATE_STORE = None
candidate = stage = demand = None
# --- end roles ---


@inlined
def same_step(t, u, speed, accel, force_fixed, force_per_kg, base_gear):
    """Whether steps ``t`` and ``u`` ask the same of the powertrain (every input of :func:`road_at` equal)."""
    return (speed[t] == speed[u] and accel[t] == accel[u] and force_fixed[t] == force_fixed[u]
            and force_per_kg[t] == force_per_kg[u] and base_gear[t] == base_gear[u])


@compiled
def stage_table(r, s, speed, accel, force_fixed, force_per_kg, base_gear, veh, mass_kg, cost, request, gear, ok):
    """Fill (steps, commands) tables with every command's stage, evaluated at the nominal state ``s``.

    A stage is a function of the step's road alone (the state is the nominal one), so a step that asks the
    same as the one before it (a stop, a cruise) or as the trip's first stop copies that row instead of
    evaluating its commands again."""
    n = cost.shape[1]
    stop = -1
    for t in range(speed.shape[0]):
        same = -1
        if t > 0 and same_step(t, t - 1, speed, accel, force_fixed, force_per_kg, base_gear):
            same = t - 1
        elif stop >= 0 and same_step(t, stop, speed, accel, force_fixed, force_per_kg, base_gear):
            same = stop
        if same >= 0:
            cost[t], request[t], gear[t], ok[t] = cost[same], request[same], gear[same], ok[same]
            continue
        if stop < 0 and speed[t] == 0.0 and accel[t] == 0.0:
            stop = t
        road = road_at(t, speed, accel, force_fixed, force_per_kg, base_gear, veh, mass_kg)
        pre = demand(r, s, road)
        for k in range(n):
            cmd = candidate(r, s, road, pre, k, n)
            cost[t, k], request[t, k], gear[t, k], ok[t, k] = stage(r, s, road, pre, cmd)


PENALTY = 1e12
"""Cost-to-go (J) of a charge from which the trip cannot end at its target: far above any trip's fuel energy
(some 1e8 J), so that a plan avoids it whenever it can, yet finite, so that it interpolates."""


@inlined
def interpolate(values, lo, step, x):
    """Linear interpolation on the uniform grid ``lo + j step``; infinite outside it."""
    return interpolate_at(values, (x - lo) / step)


@compiled
def positions(x, lo, step):
    """``x`` in place as positions ``(x - lo) / step`` on the grid ``lo + j step`` (one vectorised loop)."""
    for i in range(x.shape[0]):
        x[i] = (x[i] - lo) / step


@inlined
def interpolate_at(values, p):
    """Linear interpolation at position ``p`` (in grid steps) of ``values``; infinite outside the grid and at NaN."""
    n = values.shape[0]
    if not (p >= -1e-9 and p <= n - 1 + 1e-9):
        return np.inf
    j = min(max(int(p), 0), n - 2)
    f = min(max(p - j, 0.0), 1.0)
    return values[j] + f * (values[j + 1] - values[j])


@inlined
def dp_grid(lo, hi, target, n_levels):
    """The DP's charge grid: ``n_levels`` points at the spacing of ``[lo, hi]``, shifted up so that the target
    is a node (an end charge can then meet the target exactly instead of the next node above it)."""
    step = (hi - lo) / (n_levels - 1)
    start = target - np.floor((target - lo) / step + 1e-9) * step
    return start, start + step * (n_levels - 1)


@compiled
def dp_values(r_state, cost, request, ok, target, lo, hi, values):
    """Backward induction into ``values`` (steps + 1, levels): the least energy to the end of the trip.

    Charges below the target at the end, and charges from which no command is feasible, cost ``PENALTY``
    (more the further below the target), a finite value: a hard boundary (infinite cost, and infinite
    wherever an interpolation touches it) would, where a step changes the charge by less than one grid
    step, move the boundary up by a node at every step that must discharge and close the whole grid within
    a few hundred steps (the boundary problem of Sundström and Guzzella; the penalty is their remedy)."""
    n_steps, n_commands = cost.shape
    n_levels = values.shape[1]
    step = (hi - lo) / (n_levels - 1)
    for i in range(n_levels):
        x = lo + i * step
        values[n_steps, i] = 0.0 if x >= target - 1e-9 else PENALTY * (1.0 + (target - x) / (hi - lo))
    grid = STATE_STORE.transit_grid(r_state, lo, step, n_levels)
    after = np.empty(n_levels)
    for t in range(n_steps - 1, -1, -1):
        # commands outside, charges inside: the storage's transit from every charge of the grid and their positions
        # on it in vectorised loops (transit_levels, positions; NaN where infeasible), then the cost-to-go; each
        # charge compares its commands in the same order as a loop over commands per charge would, so the values
        # are the same to the bit
        best, ahead = values[t], values[t + 1]
        best[:] = 3.0 * PENALTY
        for k in range(n_commands):
            if ok[t, k]:
                STATE_STORE.transit_levels(r_state, grid, request[t, k], after)
                positions(after, lo, step)
                c = cost[t, k]
                for i in range(n_levels):
                    v = c + interpolate_at(ahead, after[i])
                    if v < best[i]:
                        best[i] = v


@inlined
def dp_scores(r_state, level, t, cost, request, ok, values, lo, hi, scores):
    """Stage plus cost-to-go of every command at the real charge (infinite where infeasible); where the real
    state has left the plan, the penalty's slope makes the commands that keep the most charge score best."""
    step = (hi - lo) / (values.shape[1] - 1)
    for k in range(cost.shape[1]):
        scores[k] = np.inf
        if ok[t, k]:
            after, good, chem = STATE_STORE.transit(r_state, level, request[t, k])
            if good:
                scores[k] = cost[t, k] + interpolate(values[t + 1], lo, step, after)


@inlined
def ecms_scores(r_state, level, t, factor, reference, lo, hi, cost, request, ok, scores):
    """``c + s p(x) P_storage`` of every command at charge ``level`` (infinite where infeasible), with
    Paganelli's penalty ``p(x) = 1 - ((x - x_ref) / (window / 2))^3`` that makes the storage's energy dearer
    below the reference charge ``x_ref = reference[t]`` and cheaper above it."""
    weight = factor * (1.0 - ((level - reference[t]) / (0.5 * (hi - lo))) ** 3)
    for k in range(cost.shape[1]):
        scores[k] = np.inf
        if ok[t, k]:
            after, good, chem = STATE_STORE.transit(r_state, level, request[t, k])
            if good:
                scores[k] = cost[t, k] + weight * chem


@inlined
def best_untried(scores, tried):
    """The command with the least score not tried yet (by index where every score is infinite); -1 when all
    were tried."""
    best, choice = np.inf, -1
    for k in range(scores.shape[0]):
        if not tried[k] and (choice < 0 or scores[k] < best):
            best, choice = scores[k], k
    return choice


@compiled
def ecms_reference(level0, target, speed, reference):
    """The charge an ECMS trip should hold at each step: the start for a hybrid that sustains its charge; for
    a plug-in a straight line in distance from the start down to the target, a blended discharge (Tulpule,
    Marano and Rizzoni 2009: an ECMS that follows this line spreads the storage's energy over the trip, as
    the dynamic programming does, instead of depleting it first)."""
    total = 0.0
    for t in range(speed.shape[0]):
        total += speed[t]
    covered = 0.0
    for t in range(speed.shape[0]):
        reference[t] = level0 + (target - level0) * (covered / total if total > 0.0 else 1.0)
        covered += speed[t]
    reference[speed.shape[0]] = target


@compiled
def ecms_end_level(r_state, level, factor, reference, lo, hi, cost, request, ok):
    """The charge at the end of the trip on the stage tables under ECMS with equivalence factor ``factor``
    (``-inf`` where no command is feasible at some step)."""
    half = 0.5 * (hi - lo)
    after, chem = np.empty(cost.shape[1]), np.empty(cost.shape[1])
    for t in range(cost.shape[0]):
        weight = factor * (1.0 - ((level - reference[t]) / half) ** 3)
        STATE_STORE.transit_powers(r_state, level, request[t], after, chem)
        best, after_best = np.inf, -np.inf
        for k in range(cost.shape[1]):
            if ok[t, k] and after[k] == after[k]:
                h = cost[t, k] + weight * chem[k]
                if h < best:
                    best, after_best = h, after[k]
        if not np.isfinite(best):
            return -np.inf
        level = after_best
    return level


@compiled
def ecms_factor(r_state, level, target, reference, lo, hi, cost, request, ok, factor_max, iterations):
    """The least equivalence factor in [0, factor_max] whose trip ends at or above ``target`` (bisection;
    the end charge rises with the factor)."""
    low, high = 0.0, factor_max
    if ecms_end_level(r_state, level, low, reference, lo, hi, cost, request, ok) >= target - 1e-9:
        return low
    for _ in range(iterations):
        mid = 0.5 * (low + high)
        if ecms_end_level(r_state, level, mid, reference, lo, hi, cost, request, ok) >= target - 1e-9:
            high = mid
        else:
            low = mid
    return high
