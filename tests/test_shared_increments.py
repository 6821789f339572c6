"""A shorter increment's metrics read from a longer increment's marked kernel runs are the metrics a
simulation of the shorter increment gives, to the bit (topsize.sizing.shared_increments)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from topsize.config import OptimiseConfig
from topsize.simulate import resolve_cycle
from topsize.sizing.run import build_problem
from topsize.sizing.shared_increments import IncrementShare

TOPOLOGIES = ["cv", "ev", "series-phev", "parallel-hev", "power-split"]


def problem(repeat: int, controller: str | None = None):
    config = OptimiseConfig.model_validate({
        "vehicle": "thesis-e-segment", "topologies": TOPOLOGIES, "objectives": ["wtw_co2"], "cycle": "nedc",
        "repeat": repeat, "constraints": {"mass_kg": [1000, 2400]}, "controller": controller})
    return build_problem(config)


def designs(p) -> np.ndarray:
    """Designs of every topology from small to large, so that some run out of charge or fuel within the
    longest increment and some fail at once."""
    rng = np.random.default_rng(5)
    genes = np.column_stack([rng.integers(1, 101, (120, 4)), np.repeat(np.arange(len(TOPOLOGIES)), 24)])
    genes[::6, :4] = 1                                     # the smallest sizes: early failures
    return p.canonicalise(genes)


@pytest.mark.slow
def test_shorter_increments_read_from_a_longer_run_equal_their_own_simulation():
    share = IncrementShare((1, 2, 4), resolve_cycle("nedc").n_samples)
    longest = problem(4)
    longest.share = (share, 4)
    genes = designs(longest)
    _, at_four = longest.evaluate_with_metrics(genes)
    assert (~at_four["feasible"]).sum() > 10 and at_four["feasible"].sum() > 10
    for repeat in (2, 1):
        shared, alone = problem(repeat), problem(repeat)
        shared.share = (share, repeat)
        found = sum(len(share.found(repeat, genes[genes[:, -1] == t])[0]) for t in range(len(TOPOLOGIES)))
        assert found == np.sum(~at_four["reason"].str.startswith("mass"))      # every design simulated at 4
        evaluation, metrics = shared.evaluate_with_metrics(genes)
        expected_evaluation, expected = alone.evaluate_with_metrics(genes)
        pd.testing.assert_frame_equal(metrics, expected)
        # the counts: what the shorter increment read it did not simulate, and read plus simulated is what it
        # simulates alone, designs and design-steps (topsize.sizing.counts)
        assert shared.counts.shared == found and shared.counts.simulated == 0
        assert shared.counts.shared_steps == alone.counts.simulated_steps > 0
        assert shared.counts.simulated + shared.counts.shared == alone.counts.simulated
        assert shared.counts.ruled_out == alone.counts.ruled_out == np.sum(at_four["reason"].str.startswith("mass"))
        np.testing.assert_array_equal(evaluation.objectives, expected_evaluation.objectives)
        np.testing.assert_array_equal(evaluation.violation, expected_evaluation.violation)
        if repeat == 1:
            # a design whose pack reaches its power limit in the second cycle is feasible over one
            assert (metrics["feasible"] & ~at_four["feasible"]).any()
        share.release_above(repeat)
    share.release_above(1)
    assert share.found(2, genes) is None


def test_optimal_energy_management_is_never_shared():
    """ECMS and DP choose with the whole trip in view: a problem under them simulates every design."""
    share = IncrementShare((1, 2), resolve_cycle("nedc").n_samples)
    longer = problem(2, controller="ecms")
    longer.share = (share, 2)
    genes = designs(longer)
    hybrids = genes[np.isin(genes[:, -1], [TOPOLOGIES.index(t) for t in ("series-phev", "parallel-hev", "power-split")])]
    longer.evaluate(hybrids[:12])
    assert share.found(1, hybrids[:12]) is None


def test_the_next_three_shorter_increments_are_marked_and_longer_ones_released():
    share = IncrementShare((1, 3, 5, 7, 9), 1181)
    shorter, marks = share.marks(9)
    assert shorter == [3, 5, 7] and list(marks) == [3 * 1181 - 1, 5 * 1181 - 1, 7 * 1181 - 1]
    shorter, marks = share.marks(1)
    assert shorter == [] and marks.size == 0
