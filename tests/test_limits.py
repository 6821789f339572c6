"""Bounds on the work and memory an input asks for (topsize.limits): estimated before allocating,
refused with a message naming the input, the estimate and the limit, raised deliberately."""

from __future__ import annotations

import tracemalloc

import pytest
import yaml

from topsize import limits
from topsize.cli import main
from topsize.errors import TopsizeError
from topsize.simulate import simulate, trace

EV = {"topology": "ev", "motor_kw": 80.0, "battery_kwh": 40.0}
PHEV = {"topology": "series-phev", "motor_kw": 80.0, "battery_kwh": 20.0, "apu_kw": 40.0, "tank_l": 40.0}
NEDC_SAMPLES = 1181


def _peak_bytes(call) -> int:
    tracemalloc.start()
    try:
        call()
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


@pytest.fixture(scope="module", autouse=True)
def _compiled():
    # compile (or load) the kernels outside the measurements: the EV's lean loop and the PHEV's trace loop
    simulate("thesis-e-segment", "nedc", [EV])
    trace("thesis-e-segment", "nedc", PHEV)


@pytest.mark.parametrize(("designs", "repeat", "traced"), [(1, 200, False), (1, 200, True),
                                                          pytest.param(20000, 1, False, marks=pytest.mark.slow)])
def test_memory_estimate_bounds_the_measured_peak_of_a_simulation(designs, repeat, traced):
    steps = repeat * NEDC_SAMPLES - 1
    if traced:
        measured = _peak_bytes(lambda: trace("thesis-e-segment", "nedc", PHEV, repeat=repeat))
    else:
        measured = _peak_bytes(lambda: simulate("thesis-e-segment", "nedc", [EV] * designs, repeat=repeat))
    estimate = limits.memory_bytes(designs, steps, traced)
    assert measured <= estimate, (measured, estimate)
    assert estimate <= 4 * measured  # an estimate, not a wild over-statement


@pytest.mark.slow
def test_memory_per_generation_bounds_the_measured_growth_of_a_long_ga_run():
    from topsize.config import OptimiseConfig
    from topsize.sizing.run import build_problem, run_optimisation

    def peak(generations: int) -> int:
        settings = {"initial_grid": [3, 3, 1, 1, 1], "generations": generations, "stall_generations": 10**6,
                    "tolerance": 0.0}
        config = OptimiseConfig(topologies=["ev"], optimiser={"method": "ga", "settings": settings})
        problem = build_problem(config)
        return _peak_bytes(lambda: run_optimisation(config, problem=problem))

    peak(2)                  # the kernel compiled outside the measurements; after its first generations a run
    #                          re-proposes designs its cache holds, so what grows is the per-generation bookkeeping
    per_generation = (peak(220) - peak(20)) / 200
    assert 0 < per_generation <= limits.BYTES_PER_ROUND, per_generation
    assert limits.BYTES_PER_ROUND <= 10 * per_generation


def test_a_refusal_names_the_input_the_estimate_and_the_limit():
    with pytest.raises(TopsizeError) as refused:
        limits.check("--designs", "benchmarking", 10**9, 3142)
    message = str(refused.value)
    assert message.startswith("--designs: benchmarking asks for 1e+09 designs x 3,142 steps")
    assert "3.14e+12 design-steps, above the limit of 1e+12" in message
    assert "GB of memory, above the limit of" in message
    assert "--max-work" in message and "TOPSIZE_MAX_WORK" in message and "\n" not in message


def test_limits_are_raised_deliberately_by_option_or_environment(monkeypatch):
    monkeypatch.delenv(limits.ENV_WORK, raising=False)
    monkeypatch.delenv(limits.ENV_MEMORY, raising=False)
    with pytest.raises(TopsizeError):
        limits.check("x", "a big request", 10**6, 10**7)
    monkeypatch.setenv(limits.ENV_WORK, "1e13")
    monkeypatch.setenv(limits.ENV_MEMORY, "8")
    limits.check("x", "a big request", 10**6, 10**7)          # 1e13 design-steps, 4 GB: now allowed
    assert limits.current().max_memory_gb == 8
    monkeypatch.setenv(limits.ENV_WORK, "plenty")
    with pytest.raises(TopsizeError, match="TOPSIZE_MAX_WORK='plenty': must be a number"):
        limits.current()


def test_the_global_options_raise_the_limits_for_the_command(monkeypatch, capsys, tmp_path):
    # the options set the environment (for worker processes too); monkeypatch restores it afterwards
    monkeypatch.setenv(limits.ENV_WORK, "")
    monkeypatch.setenv(limits.ENV_MEMORY, "")
    assert main(["simulate", "-t", "ev", "-s", "motor_kw=80", "-s", "battery_kwh=40", "-n", "900000000"]) == 2
    assert "--repeat" in capsys.readouterr().err
    # raised, the same request passes the limits and fails only at the option check that follows
    assert main(["--max-work", "2e12", "--max-memory-gb", "400000", "simulate", "-t", "ev", "-s", "motor_kw=80",
                 "-s", "battery_kwh=40", "-n", "900000000", "--plot", str(tmp_path)]) == 2
    assert "is a directory" in capsys.readouterr().err
    assert limits.current().max_work == 2e12
    assert main(["--max-work", "-3", "cycles"]) == 2
    assert "--max-work: must be a finite number" in capsys.readouterr().err


def _write(tmp_path, name, data) -> str:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return str(path)


STUDY = {"name": "big", "cycles": ["nedc"], "base": {"topologies": ["cv", "ev"]}}

OVERSIZED = {
    "bench designs": (["bench", "-n", "100000000"], "--designs"),
    "simulate repeat": (["simulate", "-t", "ev", "-s", "motor_kw=80", "-s", "battery_kwh=40", "-n", "100000000"],
                        "--repeat"),
    "config repeat": ("config:repeat", "repeat 100000000 of nedc"),
    "initial grid": ("config:grid", "optimiser.settings.initial_grid 100"),
    "range max-km": (["range", "-t", "ev", "-s", "motor_kw=80", "-s", "battery_kwh=40", "--max-km", "1e12"],
                     "--max-km"),
    "study max_km and step": ("study:far", "increments and optimiser.settings"),
    "study repeats": ("study:repeats", "increments and optimiser.settings"),
    "study many increments": ("study:many", "increments: the study has"),
    "ga generations 1e9": ("settings:ga:generations=1000000000", "optimiser.settings.generations 1000000000"),
    "ga generations 1e10": ("settings:ga:generations=10000000000", "optimiser.settings.generations 10000000000"),
    "weighted-sum generations": ("settings:weighted-sum:generations=1000000000",
                                 "optimiser.settings.generations 1000000000"),
    "nsga2 generations": ("settings:nsga2:generations=1000000000", "optimiser.settings.generations 1000000000"),
    "nsga2 refine_rounds": ("settings:nsga2:refine_rounds=1000000000", "optimiser.settings.refine_rounds 1000000000"),
    "nsga2 local_rounds": ("settings:nsga2:local_rounds=1000000000", "optimiser.settings.local_rounds 1000000000"),
    "nsga2 refine_draws": ("settings:nsga2:refine_draws=1000000000", "optimiser.settings.refine_draws 1000000000"),
    "exhaustive max_designs": ("settings:exhaustive:max_designs=10000000000",
                               "optimiser.settings.max_designs 10000000000"),
    "study generations": ("study:generations", "optimiser.settings.generations 1000000000"),
    "cycle of 2.1 million lines": ("cycle", "has 2,100,000 data lines, above the limit of 2,000,001"),
}


@pytest.mark.parametrize("case", list(OVERSIZED))
def test_oversized_requests_exit_2_with_one_paragraph_before_allocating(case, tmp_path, capsys, monkeypatch):
    monkeypatch.delenv(limits.ENV_WORK, raising=False)
    monkeypatch.delenv(limits.ENV_MEMORY, raising=False)
    argv, expected = OVERSIZED[case]
    if not isinstance(argv, str):
        pass
    elif argv == "config:repeat":
        argv = ["optimise", _write(tmp_path, "c.yaml", {"repeat": 100000000})]
    elif argv == "config:grid":
        argv = ["optimise", _write(tmp_path, "c.yaml", {"optimiser": {"settings": {"initial_grid": 100}}})]
    elif argv.startswith("settings:"):
        _, method, setting = argv.split(":")
        name, value = setting.split("=")
        objectives = ["wtw_co2"] if method == "ga" else ["wtw_co2", "cost"]
        config = {"objectives": objectives, "optimiser": {"method": method, "settings": {name: int(value)}}}
        argv = ["optimise", _write(tmp_path, "c.yaml", config), "--out", str(tmp_path / "run")]
    elif argv == "study:generations":
        study = {**STUDY, "increments": {"repeats": [1, 2]},
                 "base": {**STUDY["base"], "optimiser": {"settings": {"generations": 1000000000}}}}
        argv = ["study", _write(tmp_path, "s.yaml", study), "--out", str(tmp_path / "run")]
    elif argv.startswith("study:"):
        increments = {"far": {"max_km": 1.0e9, "step_km": 1.0e8}, "repeats": {"repeats": [1000000]},
                      "many": {"max_km": 1.0e7}}[argv[6:]]
        argv = ["study", _write(tmp_path, "s.yaml", {**STUDY, "increments": increments}), "--out", str(tmp_path / "run")]
    elif argv == "cycle":
        cycle = tmp_path / "long.csv"   # 2.1 million 1 s samples: some 800 MB and 20 s to parse
        cycle.write_text("time_s,speed_kmh\n" + "".join(f"{t},0\n" for t in range(2_100_000)), encoding="utf-8")
        argv = ["simulate", "-t", "ev", "-s", "motor_kw=80", "-s", "battery_kwh=40", "--cycle", str(cycle)]
    codes = []
    peak = _peak_bytes(lambda: codes.append(main(argv)))
    err = capsys.readouterr().err
    assert codes == [2], err
    assert err.startswith("error: ") and expected in err and err.count("\n") == 1 and "Traceback" not in err
    assert "limit" in err
    assert peak < 200 * 1024**2  # refused before anything large was allocated
    assert not (tmp_path / "run").exists()
