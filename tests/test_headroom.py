"""Kernel calls are made with frame-stack headroom (topsize.kernels.headroom, CPython gh-142183).

A call that lands right on the edge of the interpreter's 16 KiB frame-stack chunk maps a new chunk and
unmaps it on return; the first page of each new mapping is a fresh minor page fault. The probe calls a
leaf function many times from every stack depth up to a few hundred frames and counts the minor faults
of the worst depth: on an interpreter with the chunk edge problem one depth faults on every call; called
through :func:`call_with_headroom`, no depth may.
"""

from __future__ import annotations

import resource

import numpy as np
import pytest

from topsize.components.component_set import ComponentSet
from topsize.kernels import headroom
from topsize.kernels.headroom import call_with_headroom
from topsize.simulate import cycle_steps
from topsize.simulate import evaluate as evaluate_module
from topsize.simulate.evaluate import Evaluator
from topsize.topologies.registry import load_topology
from topsize.vehicle import load_vehicle

CALLS = 2000


def _leaf():
    return None


def _faults_of_calls(n: int) -> int:
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    for _ in range(n):
        _leaf()
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before


def _at_depth(depth: int, n: int) -> int:
    if depth:
        return _at_depth(depth - 1, n)
    return _faults_of_calls(n)


def _worst_depth_faults(depths: int = 400) -> int:
    return max(_at_depth(depth, CALLS) for depth in range(depths))


def test_no_call_below_the_headroom_frame_crosses_a_chunk_edge():
    plain = _worst_depth_faults()
    if plain < CALLS // 2:
        pytest.skip(f"this interpreter keeps a freed frame-stack chunk (worst depth: {plain} faults in {CALLS} calls)")
    assert call_with_headroom(_worst_depth_faults) < CALLS // 20


def test_the_call_passes_its_arguments_and_result_through():
    assert call_with_headroom(divmod, 17, 5) == (3, 2)
    with pytest.raises(ZeroDivisionError):
        call_with_headroom(divmod, 1, 0)
    assert call_with_headroom.__code__.co_stacksize >= headroom.HEADROOM_SLOTS


def test_the_evaluator_calls_its_kernel_through_the_headroom_frame(monkeypatch):
    calls = []

    def spy(function, *args):
        calls.append(function.__name__)
        return function(*args)

    monkeypatch.setattr(evaluate_module, "call_with_headroom", spy)
    vehicle = load_vehicle("thesis-e-segment")
    evaluator = Evaluator(vehicle, cycle_steps(vehicle, "nedc"), ComponentSet())
    sizes = np.array([[50.0, 50.0, np.nan, np.nan]])
    table = evaluator.evaluate([load_topology("cv")], np.zeros(1, dtype=np.int64), sizes)
    assert calls == ["run_batch"]
    assert bool(table["feasible"].iloc[0])
