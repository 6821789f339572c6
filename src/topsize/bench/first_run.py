"""``topsize bench --first-run``: a fresh install's first ``topsize optimise``, every cache empty.

The command a new user runs first (the README's first line) is run as a child process, through the
``topsize`` console script installed beside this interpreter (``python -m topsize`` when there is none,
as in a source checkout; the result says which), on the built-in defaults, with a new temporary kernel
cache (``TOPSIZE_CACHE_DIR``) and numba cache (``NUMBA_CACHE_DIR``), so every kernel and every cached
component function is compiled as on a new machine. Reported: the child's wall time (target:
:data:`TARGET_SECONDS`), its user and system CPU time (system time far above a second points at the
interpreter mapping memory, as :mod:`topsize.kernels.headroom` explains), the designs it evaluated and
its own optimisation time. The run's answer is not checked here; the test suite does that.
"""

from __future__ import annotations

import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from topsize.errors import TopsizeError

TARGET_SECONDS = 30.0
"""A fresh install's first ``topsize optimise`` (the developers' brief)."""


def first_run_command() -> list[str]:
    """The console script beside this interpreter, else ``python -m topsize``; then ``optimise --json``."""
    script = shutil.which("topsize", path=str(Path(sys.executable).parent))
    return ([script] if script else [sys.executable, "-m", "topsize"]) + ["optimise", "--json"]


def measure_first_run() -> dict:
    """Run the first optimise once in a child process with empty caches and time it."""
    command = first_run_command()
    with tempfile.TemporaryDirectory(prefix="topsize-first-run-") as folder:
        env = {**os.environ, "TOPSIZE_CACHE_DIR": str(Path(folder) / "kernels"),
               "NUMBA_CACHE_DIR": str(Path(folder) / "numba")}
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        done = subprocess.run(command, env=env, cwd=folder, capture_output=True, text=True)
        wall = time.perf_counter() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise TopsizeError(f"bench --first-run: `{' '.join(command)}` ended with exit code {done.returncode}: "
                           f"{done.stderr.strip()[-600:]}")
    answer = json.loads(done.stdout)
    return {"command": " ".join([Path(command[0]).name, *command[1:]]),
            "seconds": wall, "target_seconds": TARGET_SECONDS,
            "user_cpu_seconds": after.ru_utime - before.ru_utime,
            "system_cpu_seconds": after.ru_stime - before.ru_stime,
            "designs": int(answer["evaluations"]), "optimisation_seconds": float(answer["seconds"])}
