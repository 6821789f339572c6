"""A storage's transit over a whole grid of charges (``transit_grid`` and ``transit_levels``, the vectorised loop
of the dynamic programming's backward induction) and from one charge at several powers (``transit_powers``, the
ECMS factor search's) give the same bits as its one-level ``transit``, and NaN exactly where ``transit`` calls
the step infeasible.

The powers run from beyond the charge limit (held at it) to beyond what the storage can give (infeasible) and the
levels over the whole window, so a formula, a clamp or a limit that differs between the two forms breaks it.
"""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from topsize.components import battery, flywheel, ultracap
from topsize.simulate import evaluator
from topsize.topologies import load_topology

# (topology, its design's sizes in gene order, the storage's component, its module)
CASES = {
    "battery": ("series-phev", [80.0, 12.0, 40.0, 40.0], "battery", battery),
    "ultracap": ("ev-ultracap", [80.0, 200.0, np.nan, 30.0], "ultracap", ultracap),
    "flywheel": ("ev-flywheel", [80.0, 30.0, np.nan, 400.0], "flywheel", flywheel),
}


def _record(topology: str, sizes: list[float], component: str):
    run = evaluator("thesis-e-segment", "nedc")
    batch = run.prepare([load_topology(topology)], np.zeros(1, dtype=np.int64), np.array([sizes]))[0]
    placeholder, = [p for p in batch.placed if getattr(batch.topology, p) == component]
    return batch.placed[placeholder].record


def _both(module):
    @njit
    def compare(records, lo, hi, n_levels, powers):
        r = records[0]
        step = (hi - lo) / (n_levels - 1)
        grid = module.transit_grid(r, lo, step, n_levels)
        vector = np.empty((powers.shape[0], n_levels))
        by_power = np.empty((powers.shape[0], n_levels))
        chem_by_power = np.empty((powers.shape[0], n_levels))
        scalar = np.empty((powers.shape[0], n_levels))
        chem_scalar = np.empty((powers.shape[0], n_levels))
        feasible = np.zeros((powers.shape[0], n_levels), dtype=np.bool_)
        for k in range(powers.shape[0]):
            module.transit_levels(r, grid, powers[k], vector[k])
            for j in range(n_levels):
                after, ok, chem = module.transit(r, lo + j * step, powers[k])
                feasible[k, j] = ok
                scalar[k, j] = after
                chem_scalar[k, j] = chem
        after_j, chem_j = np.empty(powers.shape[0]), np.empty(powers.shape[0])
        for j in range(n_levels):
            module.transit_powers(r, lo + j * step, powers, after_j, chem_j)
            by_power[:, j] = after_j
            chem_by_power[:, j] = chem_j
        return vector, by_power, chem_by_power, scalar, chem_scalar, feasible
    return compare


@pytest.mark.parametrize("name", sorted(CASES))
def test_transit_over_a_grid_or_several_powers_is_transit_at_each(name):
    topology, sizes, component, module = CASES[name]
    records = _record(topology, sizes, component)
    lo, hi = module.level_bounds(records[0])
    powers = np.concatenate([np.linspace(-400e3, 400e3, 161), [0.0, 1.0, -1.0]])
    vector, by_power, chem_by_power, scalar, chem_scalar, feasible = _both(module)(records, lo, hi, 200, powers)
    for values in (vector, by_power):
        assert np.array_equal(np.isnan(values), ~feasible)
        assert np.array_equal(values[feasible], scalar[feasible])        # the same bits, not close
    assert np.array_equal(chem_by_power[feasible], chem_scalar[feasible])
    # the range tested reaches both kinds of step: feasible ones and infeasible ones at every level
    assert feasible.any(axis=0).all() and (~feasible).any(axis=0).all()
