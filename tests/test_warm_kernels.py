"""A first run's missing kernels compiled side by side (:mod:`topsize.kernels.warm`): with an empty kernel
cache every kernel the run needs is missing, one per arrangement, components and controller; after the warm-up
each has compiled code on disk (a child process compiled some of them) and the run's metrics are those of a
run that compiled everything itself; with one core, or one missing kernel, nothing is started."""

from __future__ import annotations

import numpy as np
import pytest

from topsize.components.component_set import ComponentSet
from topsize.kernels import cache, loader, warm
from topsize.simulate import cycle_steps
from topsize.simulate.evaluate import Evaluator
from topsize.topologies.registry import load_topology
from topsize.vehicle import load_vehicle


@pytest.fixture
def empty_cache(monkeypatch, tmp_path):
    """A new, empty kernel cache for this test (the kernels load again in this process)."""
    monkeypatch.setattr(cache, "_CACHE", [])
    monkeypatch.setattr(loader, "_LOADED", {})
    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path / "cache"))


def _evaluator():
    vehicle = load_vehicle("thesis-e-segment")
    return Evaluator(vehicle, cycle_steps(vehicle, "nedc"), ComponentSet())


def _metrics(evaluator, topologies):
    sizes = np.array([[60.0, 50.0, np.nan, np.nan], [70.0, 40.0, np.nan, np.nan]])
    return evaluator.evaluate(topologies, np.arange(2, dtype=np.int64), sizes)


@pytest.mark.slow
def test_the_missing_kernels_are_compiled_over_two_processes(empty_cache, monkeypatch):
    evaluator = _evaluator()
    topologies = [load_topology("cv"), load_topology("ev"), load_topology("cv")]
    assert [t.name for t in warm.missing(evaluator, topologies)] == ["cv", "ev"]   # one per kernel
    calls = []
    real = warm.compile_kernels
    monkeypatch.setattr(warm, "compile_kernels", lambda e, ts: calls.append([t.name for t in ts]) or real(e, ts))
    assert warm.warm_kernels(evaluator, topologies, cores=2) == ["cv", "ev"]
    assert calls == [["cv"]]                    # this process compiled cv, the child ev
    assert warm.missing(evaluator, topologies) == []
    assert warm.warm_kernels(evaluator, topologies, cores=2) == []   # nothing left to warm
    table = _metrics(evaluator, topologies[:2])
    assert table["feasible"].all() and (table["wtw_co2_g_per_km"] > 0).all()


@pytest.mark.slow
def test_the_warmed_kernels_give_the_metrics_of_kernels_compiled_in_the_run(empty_cache, monkeypatch, tmp_path):
    evaluator = _evaluator()
    topologies = [load_topology("cv"), load_topology("ev")]
    warm.warm_kernels(evaluator, topologies, cores=2)
    warmed = _metrics(evaluator, topologies)
    monkeypatch.setattr(cache, "_CACHE", [])
    monkeypatch.setattr(loader, "_LOADED", {})
    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path / "second"))
    own = _metrics(_evaluator(), topologies)
    assert warmed.equals(own)


def test_one_core_or_one_missing_kernel_starts_nothing(empty_cache, monkeypatch):
    started = []
    monkeypatch.setattr(warm.subprocess, "Popen", lambda *a, **k: started.append(a))
    monkeypatch.setattr(warm, "compile_kernels", lambda e, ts: started.append(ts))
    evaluator = _evaluator()
    assert warm.warm_kernels(evaluator, [load_topology("cv"), load_topology("ev")], cores=1) == []
    assert warm.warm_kernels(evaluator, [load_topology("cv"), load_topology("cv")], cores=2) == []
    assert started == []
