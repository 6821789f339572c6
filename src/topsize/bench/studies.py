"""``topsize bench --study NAME [--quick]``: a whole study's wall time and throughput, by number of workers.

The study runs as ``topsize study`` runs it (a run folder, here a temporary one, with its journal and
tables; no report), once per worker count (default: 1, then every usable core). Reported per run:

* wall time, and CPU time (this process plus the tasks on the workers);
* designs evaluated (the optimisers' count, as in the run folder's summary);
* design-seconds per second: every evaluated design times the seconds of its case's cycle
  (repeated), over the wall time. This is the work the study stands for; what the run does not
  simulate (designs outside the mass window, designs a longer increment already simulated, the rest
  of a cycle after a failure) makes the figure higher, as it should for a measure of the study's speed;
* the simulations, per case and in all (:mod:`topsize.sizing.counts`): designs ruled out before their cycle,
  read from a longer increment's snapshots, and simulated, with the design-seconds simulated and the
  design-seconds the same run simulates without the sharing (simulated plus read: the metrics, and so the
  optimiser's path, are the same either way).
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from topsize.studies.registry import load_study
from topsize.studies.run import run_study


def measure_study(spec: str, quick: bool, workers: int | None = None, scheduler: str | None = None,
                  quiet: bool = True) -> dict:
    """Run the study once into a temporary folder and time it (``quiet=False``: with its progress line)."""
    study = load_study(spec, quick=quick)
    with tempfile.TemporaryDirectory(prefix="topsize-bench-") as folder:
        cpu = time.process_time()
        start = time.perf_counter()
        run = run_study(study, Path(folder) / "run", workers=workers, quiet=quiet, scheduler=scheduler)
        wall = time.perf_counter() - start
        client_cpu = time.process_time() - cpu
    summary = run.summary
    on_workers = summary["workers"] > 1 or scheduler is not None   # else the tasks ran in this process
    return {
        "study": study.name + (" --quick" if quick else ""),
        "workers": summary["workers"],
        "executed_on": summary["executed_on"],
        "cases": summary["cases"],
        "seconds": wall,
        "cpu_seconds": client_cpu + (summary["task_cpu_seconds"] if on_workers else 0.0),
        "designs": int(summary["evaluations"]),
        "design_seconds_per_second": summary["design_seconds"] / wall,
        "simulations": summary["simulations"],
    }
