"""Call a compiled kernel with room on the interpreter's frame stack, so numba's compilation runs at full speed.

CPython 3.11 and later keep Python frames in 16 KiB chunks of memory: a call that does not fit in the
current chunk maps a new one, and its return unmaps it again. A deep call chain that keeps returning and
calling again right at a chunk's edge therefore pays an ``mmap``/``munmap`` pair for each call (CPython
issue gh-142183, "Calls across stack chunks perform badly"; a one-chunk cache fixed it in the 3.13 and 3.14
branches in March 2026, not in 3.11 or 3.12). Numba's compiler is such a chain: it copies a function's IR
with a recursive ``copy.deepcopy`` for every inlined call. Whether it sits on a chunk's edge depends only
on how deep the caller's stack is, so the same compilation took 46-57 s from the ``topsize`` console script
and 24-25 s from ``python -m topsize`` (2.1 million ``mmap``/``munmap`` pairs, 20 s of system time, against
1.4 s; default ``topsize optimise``, every cache empty, this machine, 2026-12-24).

:func:`call_with_headroom` calls through a frame whose evaluation stack is declared
:data:`HEADROOM_SLOTS` slots (512 KiB) deep and never used: the interpreter gives that frame a fresh 1 MiB
chunk, and every frame the call makes below it (a compilation is a few hundred frames deep) fits in that
chunk's remaining half, so no call crosses a chunk's edge. One 1 MiB mapping per kernel call, against a
kernel call of milliseconds; what the kernel computes is unchanged.
"""

from __future__ import annotations

HEADROOM_SLOTS = 64 * 1024
"""Evaluation-stack slots (8 bytes each) declared by the calling frame: 512 KiB, which the interpreter
rounds up to a 1 MiB chunk (the frame plus its 1000-slot minimum overhead, doubled from 16 KiB)."""


def call_with_headroom(function, *args):
    """``function(*args)``, called from a frame that starts its own 1 MiB frame-stack chunk."""
    return function(*args)


call_with_headroom.__code__ = call_with_headroom.__code__.replace(
    co_stacksize=call_with_headroom.__code__.co_stacksize + HEADROOM_SLOTS)
