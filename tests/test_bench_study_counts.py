"""``topsize bench --study``'s simulations per case: the design-seconds simulated, and without the sharing of
longer increments (simulated plus read), for each case and in all."""

from __future__ import annotations

import numpy as np
from rich.console import Console

from topsize.bench.cycles import simulations_table
from topsize.sizing.counts import SimulationCount, total


def case(index: int, increment: int, ruled_out: int, simulated: int, simulated_steps: int, shared: int,
         shared_steps: int) -> dict:
    return {"case": index, "scenario": "s", "cycle": "nedc", "increment": increment,
            "evaluations": ruled_out + simulated + shared, "ruled_out": ruled_out, "simulated": simulated,
            "simulated_steps": simulated_steps, "shared": shared, "shared_steps": shared_steps}


def rendered(result: dict) -> list[str]:
    console = Console(width=250, record=True)
    console.print(simulations_table(result))
    return console.export_text().splitlines()


def test_the_table_gives_each_case_and_all_with_what_the_sharing_saved():
    cases = [case(0, 3, 10, 40, 300_000, 0, 0), case(1, 1, 5, 20, 30_000, 30, 10_000)]
    result = {"workers": 1, "simulations": {"cases": cases, "total": total(cases)}}
    lines = rendered(result)
    longer = next(line for line in lines if "0 s / nedc x3" in line)
    shorter = next(line for line in lines if "1 s / nedc x1" in line)
    every = next(line for line in lines if " all " in line)
    assert "0.0%" in longer and "3e+05" in longer
    # 30 000 design-seconds simulated, 40 000 without the sharing: a quarter saved
    assert "25.0%" in shorter and "3e+04" in shorter and "4e+04" in shorter
    # in all 330 000 simulated of 340 000: 2.9 % saved; 105 designs evaluated, 15 ruled out, 30 read, 60 simulated
    assert "2.9%" in every and "105" in every and "3.3e+05" in every and "3.4e+05" in every


def test_counts_add_kernel_runs_by_their_steps():
    counts = SimulationCount()
    counts.add_simulated(np.array([[0, -1, 1180], [3, 20, 21]]))     # one finished, one failed at step 20
    counts.add_shared(np.array([[0, -1, 1180]]))
    counts.add_ruled_out(4)
    assert counts.as_dict() == {"ruled_out": 4, "simulated": 2, "simulated_steps": 1201, "shared": 1,
                                "shared_steps": 1180}
    assert total([counts.as_dict(), {}]) == counts.as_dict()
