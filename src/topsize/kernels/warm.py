"""Compile the kernels a run is missing side by side, one process per usable core, before it starts.

A fresh install's first ``topsize optimise`` compiles one kernel per arrangement of its topologies (the
built-in defaults: four, about 20 s of numba's compiler on one core), one after the other, in the first
generation. :func:`warm_kernels` finds the topologies whose kernel has no compiled code on disk yet (its
entry function's numba index file is absent) and, when there are at least two of them and at least two
usable cores, compiles them in parallel: this process takes every ``cores``-th one and each of ``cores - 1``
child processes (``python -m topsize.kernels.warm``, the evaluator and its topologies pickled on standard
input) the others, each by simulating one design of mid-range sizes; then it waits for the children, and
the run loads their compiled code from the kernel cache as it would load a warm cache's. A child that fails
costs nothing but its time: the run compiles that kernel itself when it first needs it. What the kernels
compute is unchanged; only the lean rule-based entry and the optimal one (for ECMS or DP) are warmed, not the
trace's or the marked one.
"""

from __future__ import annotations

import pickle
import subprocess
import sys
from pathlib import Path

import numpy as np

from topsize.components import sized
from topsize.kernels import cycle as codegen
from topsize.kernels.cache import cache_dir

CHILD_TIMEOUT_S = 600.0
"""The longest a child may compile (a compilation takes seconds; a hung child is left behind after this)."""


def _entry(evaluator, topology):
    kernel = codegen.kernel_for(topology)
    return kernel.run_batch if evaluator.management(topology) == "rule" else kernel.run_batch_optimal


def is_compiled(evaluator, topology) -> bool:
    """Whether numba's cache holds compiled code of the entry ``evaluator`` calls for ``topology``."""
    try:
        return Path(_entry(evaluator, topology)._cache._cache_file._index_path).is_file()
    except AttributeError:   # a numba whose cache is laid out otherwise: never warm it
        return True


def missing(evaluator, topologies) -> list:
    """The topologies whose kernel (one per arrangement, components and controller) is not compiled yet."""
    seen, out = set(), []
    for topology in topologies:
        key = (codegen.identity(topology), evaluator.management(topology))
        if key not in seen and not is_compiled(evaluator, topology):
            out.append(topology)
        seen.add(key)
    return out


def compile_kernels(evaluator, topologies) -> None:
    """Compile each topology's entry by simulating one design with every sized component at mid-range."""
    for topology in topologies:
        sizes = np.full((1, 4), np.nan)
        for column, component in enumerate(topology.gene_components()):
            if sized(component):
                bounds = evaluator.components.bounds(component)
                sizes[0, column] = 0.5 * (bounds.lower + bounds.upper)
        batch = evaluator.prepare([topology], np.zeros(1, dtype=np.int64), sizes)[0]
        evaluator.run(batch)


def warm_kernels(evaluator, topologies, cores: int) -> list[str]:
    """Compile the missing kernels over ``cores`` processes (this one included); the names of the topologies
    compiled here and in the children. Nothing happens with fewer than two missing kernels or cores."""
    todo = missing(evaluator, topologies)
    cores = min(cores, len(todo))
    if cores < 2:
        return []
    cache_dir()   # chosen before the children start: a temporary fallback reaches them in the environment
    children = []
    for k in range(1, cores):
        child = subprocess.Popen([sys.executable, "-m", "topsize.kernels.warm"], stdin=subprocess.PIPE,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        child.stdin.write(pickle.dumps((evaluator, todo[k::cores])))
        child.stdin.close()
        children.append(child)
    try:
        compile_kernels(evaluator, todo[0::cores])
    except BaseException:   # an interrupt or a failure here: the children's work is not waited for
        for child in children:
            child.kill()
        raise
    for child in children:
        try:
            child.wait(timeout=CHILD_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            child.kill()
    return [t.name for t in todo]


def _child() -> None:
    evaluator, topologies = pickle.loads(sys.stdin.buffer.read())
    compile_kernels(evaluator, topologies)


if __name__ == "__main__":
    _child()
