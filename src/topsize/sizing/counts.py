"""How many simulations an optimisation ran, and what it saved: per problem (one case of a study, or one
``topsize optimise``), counted where the designs are evaluated (:mod:`topsize.sizing.problem`).

* ``ruled_out``: designs a static limit (mass, cost) or a performance limit ruled out, never simulated;
* ``simulated`` and ``simulated_steps``: designs the cycle kernel ran, and the design-steps it ran (a design
  stops at the step it fails);
* ``shared`` and ``shared_steps``: designs read from a longer increment's snapshots instead of simulated
  (:mod:`topsize.sizing.shared_increments`; the same metrics to the bit), and the design-steps they stand for.

Without the sharing, the ``shared`` designs would have been simulated: ``simulated + shared`` designs and
``simulated_steps + shared_steps`` design-steps is what the same optimisation costs without it (the metrics,
and so the optimiser's path, are the same either way). The final designs' metrics, simulated again after the
optimisation when no journal holds them, count as simulated too.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields

import numpy as np


@dataclass
class SimulationCount:
    ruled_out: int = 0
    simulated: int = 0
    simulated_steps: int = 0
    shared: int = 0
    shared_steps: int = 0

    def add_ruled_out(self, designs: int) -> None:
        self.ruled_out += int(designs)

    def add_simulated(self, status: np.ndarray) -> None:
        """A kernel run's designs (its ``status``: one row per design, the steps it ran in column 2)."""
        self.simulated += len(status)
        self.simulated_steps += int(status[:, 2].sum())

    def add_shared(self, status: np.ndarray) -> None:
        """Designs read from snapshots (their ``status`` as a simulation of this increment would give it)."""
        self.shared += len(status)
        self.shared_steps += int(status[:, 2].sum())

    def as_dict(self) -> dict[str, int]:
        return asdict(self)


def total(counts: list[dict]) -> dict[str, int]:
    """The sum of several :meth:`SimulationCount.as_dict` (a study's cases)."""
    return {f.name: int(sum(c.get(f.name, 0) for c in counts)) for f in fields(SimulationCount)}
