"""Studies: cases over scenarios x cycles x increments, run folders, determinism, workers, errors."""

from __future__ import annotations

import json
import textwrap
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import topsize.studies.execute as study_execute_module
from topsize.cli import main
from topsize.config import OptimiseConfig
from topsize.errors import TopsizeError
from topsize.objectives import parse_objective
from topsize.optimise import make_settings
from topsize.sizing.run import build_problem, vehicle_of
from topsize.simulate import cycle_steps, resolve_cycle
from topsize.studies import Increments, list_studies, load_study, run_study
from topsize.studies.cases import expand
from topsize.topologies import load_topology

KEY_COLUMNS = ["scenario", "cycle", "increment", "range_km", "topology"]
SIZE_COLUMNS = {"engine_l", "motor_kw", "battery_kwh", "tank_l", "apu_kw", "flywheel_kj", "fuelcell_kw", "h2_kg",
                "ultracap_wh"}
SIZES_OF = {"cv": {"engine_l", "tank_l"}, "ev": {"motor_kw", "battery_kwh"}}

STUDY = """\
    name: tiny
    description: two single-objective scenarios and one front, NEDC x1 and x3
    seed: 3
    base:
      topologies: [cv, ev]
      objectives: [wtw_co2]
      optimiser:
        method: ga
        settings: {initial_grid: [3, 3, 1, 1, 2], generations: 4, stall_generations: 2}
    cycles: [nedc]
    increments: {repeats: [1, 3]}
    scenarios:
      - name: co2
      - name: mass
        changes: {objectives: [mass]}
      - name: front
        changes: {objectives: [cost, wtw_co2], optimiser: {method: nsga2, settings: {population: 16, generations: 5}}}
    """


def write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def read_tables(folder: Path) -> dict[str, pd.DataFrame]:
    return {name: pd.read_csv(folder / f"{name}.csv") for name in ("transitions", "pareto", "convergence")}


def without_seconds(frame: pd.DataFrame) -> pd.DataFrame:
    return frame.drop(columns=[c for c in frame.columns if c == "seconds"])


def assert_same_tables(a: dict[str, pd.DataFrame], b: dict[str, pd.DataFrame]) -> None:
    assert set(a) == set(b)
    for name in a:
        pd.testing.assert_frame_equal(without_seconds(a[name]).reset_index(drop=True),
                                      without_seconds(b[name]).reset_index(drop=True), obj=name)


def dominates(a, b) -> bool:
    return all(x <= y for x, y in zip(a, b)) and any(x < y for x, y in zip(a, b))


@pytest.fixture(scope="module")
def study_file(tmp_path_factory) -> Path:
    return write(tmp_path_factory.mktemp("study"), "tiny.yaml", STUDY)


@pytest.fixture(scope="module")
def cli_run(study_file, tmp_path_factory) -> Path:
    """``topsize study tiny.yaml --out DIR --quiet`` (the default workers: every usable core)."""
    folder = tmp_path_factory.mktemp("cli") / "run"
    assert main(["study", str(study_file), "--out", str(folder), "--quiet"]) == 0
    return folder


@pytest.fixture(scope="module")
def nedc_km() -> float:
    return cycle_steps(vehicle_of(OptimiseConfig()), "nedc").distance_m / 1e3


# --------------------------------------------------------------------------------------------------
# the run folder
# --------------------------------------------------------------------------------------------------

@pytest.mark.slow
def test_run_folder_holds_config_summary_and_tables(cli_run, study_file):
    names = {p.name for p in cli_run.iterdir()}
    assert {"config.json", "summary.json", "transitions.csv", "pareto.csv", "convergence.csv"} <= names
    config = json.loads((cli_run / "config.json").read_text())
    # the resolved study: every default filled in, the base a complete optimisation config
    assert config["name"] == "tiny" and config["seed"] == 3
    assert set(config["base"]) == set(OptimiseConfig.model_fields)
    assert config["base"]["vehicle"] == "thesis-e-segment"
    assert config["base"]["components"]["battery"]["bounds_kwh"] == {"lower": 8.0, "upper": 80.0}
    assert [s["name"] for s in config["scenarios"]] == ["co2", "mass", "front"]
    assert load_study(study_file) == type(load_study(study_file)).model_validate(config)
    summary = json.loads((cli_run / "summary.json").read_text())
    assert summary["study"] == "tiny"
    assert summary["cases"] == 3 * 2
    assert {"transitions", "pareto", "convergence"} <= set(summary["tables"])
    # evaluations: the sum over the cases (a front's rows share their case's count)
    transitions = pd.read_csv(cli_run / "transitions.csv")
    pareto = pd.read_csv(cli_run / "pareto.csv").drop_duplicates(["scenario", "cycle", "increment"])
    assert (transitions["evaluations"] > 0).all() and (pareto["evaluations"] > 0).all()
    assert summary["evaluations"] == transitions["evaluations"].sum() + pareto["evaluations"].sum()


@pytest.mark.slow
def test_transitions_table_columns_and_rows(cli_run, nedc_km):
    table = pd.read_csv(cli_run / "transitions.csv")
    columns = list(table.columns)
    assert columns[:5] == KEY_COLUMNS
    assert columns[5] == "variant"                  # the README's topology number, beside its name
    assert set(columns[6:15]) == SIZE_COLUMNS
    for metric in ("wtw_co2_g_per_km", "mass_kg", "cost_usd", "feasible", "reason"):
        assert metric in columns[15:]
    # one row per single-objective case, in case order
    assert list(zip(table["scenario"], table["increment"])) == [("co2", 1), ("co2", 3), ("mass", 1), ("mass", 3)]
    assert set(table["cycle"]) == {"nedc"}
    assert table["feasible"].all()
    np.testing.assert_allclose(table["range_km"], table["increment"] * nedc_km, rtol=1e-9)
    np.testing.assert_allclose(table["distance_km"], table["range_km"], rtol=1e-9)
    for row in table.itertuples():
        assert row.topology in SIZES_OF
        assert row.variant == load_topology(row.topology).variant
        for column in SIZE_COLUMNS:
            given = not pd.isna(getattr(row, column))
            assert given == (column in SIZES_OF[row.topology]), f"{row.scenario} x{row.increment}: {column}"
        assert 1000 <= row.mass_kg <= 1600


@pytest.mark.slow
def test_scenario_changes_are_applied(cli_run):
    table = pd.read_csv(cli_run / "transitions.csv").set_index(["scenario", "increment"])
    for increment in (1, 3):
        co2, mass = table.loc[("co2", increment)], table.loc[("mass", increment)]
        assert mass["mass_kg"] <= co2["mass_kg"]
        assert co2["wtw_co2_g_per_km"] <= mass["wtw_co2_g_per_km"]


@pytest.mark.slow
def test_pareto_table_for_the_two_objective_scenario(cli_run, nedc_km):
    table = pd.read_csv(cli_run / "pareto.csv")
    columns = list(table.columns)
    assert columns[:3] == ["scenario", "cycle", "increment"]
    assert "topology" in columns and SIZE_COLUMNS <= set(columns)
    assert columns.index("topology") < min(columns.index(c) for c in SIZE_COLUMNS)
    assert {"cost_usd", "wtw_co2_g_per_km", "feasible"} <= set(columns)
    assert set(table["scenario"]) == {"front"}
    assert set(table["increment"]) == {1, 3}
    assert table["feasible"].all()
    np.testing.assert_allclose(table["range_km"], table["increment"] * nedc_km, rtol=1e-9)
    for increment, front in table.groupby("increment"):
        assert len(front) >= 2
        points = list(zip(front["cost_usd"], front["wtw_co2_g_per_km"]))
        for i, a in enumerate(points):
            for j, b in enumerate(points):
                assert i == j or not dominates(a, b), f"x{increment}: point {i} dominates point {j}"


@pytest.mark.slow
def test_convergence_table_has_every_case(cli_run):
    table = pd.read_csv(cli_run / "convergence.csv")
    assert list(table.columns[:4]) == ["case", "scenario", "cycle", "increment"]
    assert sorted(set(table["case"])) == list(range(6))


# --------------------------------------------------------------------------------------------------
# determinism: workers and seeds
# --------------------------------------------------------------------------------------------------

@pytest.mark.slow
def test_two_workers_and_a_rerun_give_the_same_tables(cli_run, study_file, tmp_path):
    study = load_study(study_file)
    parallel = run_study(study, tmp_path / "parallel", workers=2, quiet=True)
    serial = run_study(study, tmp_path / "serial", workers=1, quiet=True)
    reference = read_tables(cli_run)
    assert_same_tables(read_tables(tmp_path / "parallel"), reference)
    assert_same_tables(read_tables(tmp_path / "serial"), reference)
    # the in-memory tables agree with the files
    assert_same_tables({k: v for k, v in parallel.tables.items() if k in reference},
                       {k: v for k, v in serial.tables.items() if k in reference})
    assert parallel.summary["workers"] == 2 and parallel.summary["cases"] == 6
    # the simulation counts: every evaluated design was ruled out, read from a longer increment or simulated;
    # in one process a chain is one task, so its shorter increment reads designs from the longer one, while
    # two workers cut the chains into one-case tasks; the same tables mean the same designs evaluated, so what
    # both runs cost without the sharing (simulated + read) is the same
    samples = resolve_cycle("nedc").n_samples           # a case of increment k runs k samples - 1 steps
    for run in (parallel, serial):
        counts = run.summary["simulations"]
        for case in counts["cases"]:
            assert case["evaluations"] == case["ruled_out"] + case["shared"] + case["simulated"] > 0
            assert 0 < case["simulated_steps"] <= case["simulated"] * (case["increment"] * samples - 1)
            assert case["shared_steps"] <= case["shared"] * (case["increment"] * samples - 1)
        for key, value in counts["total"].items():
            assert value == sum(case[key] for case in counts["cases"])
    cost = {name: {c["case"]: (c["simulated"] + c["shared"], c["simulated_steps"] + c["shared_steps"])
                   for c in run.summary["simulations"]["cases"]} for name, run in (("parallel", parallel), ("serial", serial))}
    assert cost["parallel"] == cost["serial"]
    assert parallel.summary["simulations"]["total"]["shared"] == 0 < serial.summary["simulations"]["total"]["shared"]
    shorter = [c for c in serial.summary["simulations"]["cases"] if c["increment"] == 1]
    assert all(c["shared"] > 0 and c["shared_steps"] > 0 for c in shorter)


@pytest.mark.slow
def test_run_study_without_a_folder_returns_the_tables(study_file):
    study = load_study(study_file)
    # a one-scenario slice keeps this fast
    small = study.model_copy(update={"scenarios": study.scenarios[:1]})
    run = run_study(small, None, quiet=True)
    assert run.out_dir is None
    assert list(run.tables["transitions"]["scenario"]) == ["co2", "co2"]
    assert "pareto" not in run.tables


def test_each_case_has_its_own_seed_fixed_by_the_study_seed(study_file):
    study = load_study(study_file)
    seeds = [case.config["seed"] for case in expand(study)]
    assert len(set(seeds)) == len(seeds) == 6
    assert seeds == [case.config["seed"] for case in expand(study)]
    other = [case.config["seed"] for case in expand(study.model_copy(update={"seed": 4}))]
    assert other != seeds
    cases = expand(study)
    assert [(c.scenario, c.cycle, c.increment) for c in cases] == [
        (s, "nedc", k) for s in ("co2", "mass", "front") for k in (1, 3)]
    assert all(c.config["repeat"] == c.increment and c.config["cycle"] == c.cycle for c in cases)
    front = [c for c in cases if c.scenario == "front"]
    assert all(c.config["optimiser"]["method"] == "nsga2" for c in front)
    assert all(c.config["objectives"] == ["cost", "wtw_co2"] for c in front)


# --------------------------------------------------------------------------------------------------
# increments
# --------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("increments, cycle_km, expected", [
    ({"max_km": 100}, 11.0, [1, 2, 3, 4, 5, 6, 7, 8, 9]),
    ({"max_km": 100, "every": 3}, 11.0, [1, 4, 7, 9]),          # the last increment is always kept
    ({"max_km": 99, "every": 4}, 11.0, [1, 5, 9]),
    ({"max_km": 5}, 11.0, [1]),                                 # at least one
    ({"max_km": 3 * 10.931388888888888}, 10.931388888888888, [1, 2, 3]),   # an exact multiple counts
    ({"max_km": 450, "every": 6}, 10.931388888888888, [1, 7, 13, 19, 25, 31, 37, 41]),
    ({"repeats": [3, 1, 3, 6]}, 11.0, [1, 3, 6]),
])
def test_increments_choose_the_expected_repeats(increments, cycle_km, expected):
    assert Increments(**increments).for_cycle(cycle_km) == expected


@pytest.mark.parametrize("increments", [{}, {"repeats": [1], "max_km": 50}, {"repeats": []}, {"repeats": [0, 1]},
                                        {"max_km": -1}, {"max_km": 10, "every": 0}])
def test_invalid_increments_are_refused(increments):
    with pytest.raises(ValueError):
        Increments(**increments)


def test_max_km_increments_follow_each_cycles_length(tmp_path):
    path = write(tmp_path, "s.yaml", """\
        name: lengths
        cycles: [nedc, cadc-urban]
        increments: {max_km: 25}
        """)
    cases = expand(load_study(path))
    vehicle = vehicle_of(OptimiseConfig())
    for cycle in ("nedc", "cadc-urban"):
        km = cycle_steps(vehicle, cycle).distance_m / 1e3
        expected = list(range(1, max(1, int(25 // km)) + 1))
        assert [c.increment for c in cases if c.cycle == cycle] == expected
    assert {c.cycle for c in cases} == {"nedc", "cadc-urban"}


# --------------------------------------------------------------------------------------------------
# built-in studies
# --------------------------------------------------------------------------------------------------

def test_the_built_in_studies_are_listed():
    assert {"thesis-ch5", "thesis-ch6", "thesis-ch6-sensitivity", "thesis-ch7"} <= set(list_studies())


@pytest.mark.slow
@pytest.mark.parametrize("name", list_studies())
def test_every_built_in_study_loads_and_expands_to_runnable_cases(name):
    full, quick = load_study(name), load_study(name, quick=True)
    assert full.name == quick.name == name
    full_cases, quick_cases = expand(full), expand(quick)
    assert 0 < len(quick_cases) <= len(full_cases)
    for cases in (full_cases, quick_cases):
        checked = set()
        for case in cases:
            config = OptimiseConfig.model_validate(case.config)
            for topology in config.topologies:
                load_topology(topology)
            for objective in config.objectives:
                parse_objective(objective)
            method = config.method
            make_settings(method, config.optimiser.settings)
            assert (len(config.objectives) == 1) == (method in ("ga", "exhaustive")), \
                f"{name} {case.scenario}: {method} with {config.objectives}"
            if case.scenario not in checked:         # constraints reachable: once per scenario
                build_problem(config.model_copy(update={"repeat": 1}))
                checked.add(case.scenario)


# --------------------------------------------------------------------------------------------------
# errors: exit 2, naming the problem
# --------------------------------------------------------------------------------------------------

def study_error(capsys, path: Path, out: Path) -> str:
    capsys.readouterr()
    code = main(["study", str(path), "--out", str(out), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err
    message = err.strip()
    assert message.startswith("error: ") and "\n" not in message
    return message


def test_unknown_top_level_key_exits_2(tmp_path, capsys):
    path = write(tmp_path, "s.yaml", STUDY.replace("seed: 3", "seeed: 3"))
    message = study_error(capsys, path, tmp_path / "out")
    assert str(path) in message and "seeed" in message and "did you mean 'seed'" in message


def test_unknown_scenario_key_exits_2(tmp_path, capsys):
    path = write(tmp_path, "s.yaml", STUDY.replace("changes: {objectives: [mass]}", "chnages: {objectives: [mass]}"))
    message = study_error(capsys, path, tmp_path / "out")
    assert "chnages" in message and "scenarios" in message


def test_unknown_scenario_key_suggests_the_nearest_name(tmp_path, capsys):
    path = write(tmp_path, "s.yaml", STUDY.replace("changes: {objectives: [mass]}", "chnages: {objectives: [mass]}"))
    message = study_error(capsys, path, tmp_path / "out")
    assert "did you mean 'changes'" in message
    assert ".." not in message


@pytest.mark.parametrize("text, expected", [
    ("increments: {repeats: [1]}\nbase: {topologis: [ev]}\n", ("base.topologis", "did you mean 'topologies'")),
    ("increments: {max_kms: 100}\n", ("increments", "max_kms", "did you mean 'max_km'")),
])
def test_unknown_nested_key_exits_2(tmp_path, capsys, text, expected):
    path = write(tmp_path, "s.yaml", "name: x\ncycles: [nedc]\n" + text)
    message = study_error(capsys, path, tmp_path / "out")
    for fragment in expected:
        assert fragment in message


def test_missing_study_file_exits_2(tmp_path, capsys):
    message = study_error(capsys, tmp_path / "nowhere.yaml", tmp_path / "out")
    assert "nowhere.yaml" in message and "not found" in message


def test_bad_scenario_change_exits_2_naming_the_scenario(tmp_path, capsys):
    path = write(tmp_path, "s.yaml", STUDY.replace("changes: {objectives: [mass]}", "changes: {topologis: [ev]}"))
    message = study_error(capsys, path, tmp_path / "out")
    assert "scenarios[mass]" in message and "topologis" in message and "did you mean 'topologies'" in message


def test_bad_scenario_value_exits_2(tmp_path, capsys):
    path = write(tmp_path, "s.yaml", STUDY.replace("changes: {objectives: [mass]}", "changes: {repeat: 0}"))
    message = study_error(capsys, path, tmp_path / "out")
    assert "scenarios[mass]" in message and "repeat" in message


def test_unknown_study_name_exits_2(tmp_path, capsys):
    message = study_error(capsys, Path("thesis-ch8"), tmp_path / "out")
    assert "thesis-ch8" in message and "did you mean 'thesis-ch" in message


@pytest.mark.parametrize("change", ["{topologies: [ev2]}", "{objectives: [mas]}",
                                    "{optimiser: {settings: {generation: 3}}}"])
def test_bad_scenario_name_is_reported_before_any_case_runs(tmp_path, monkeypatch, change):
    text = STUDY.replace("changes: {objectives: [mass]}", f"changes: {change}").replace("name: mass", "name: heavy")
    path = write(tmp_path, "s.yaml", text)
    ran = []
    real = study_execute_module.optimise_case

    def counting(case, *args, **kwargs):
        ran.append(case.index)
        return real(case, *args, **kwargs)

    monkeypatch.setattr(study_execute_module, "optimise_case", counting)
    with pytest.raises(TopsizeError) as caught:
        run_study(load_study(path), tmp_path / "out", quiet=True, workers=1)
    assert "heavy" in str(caught.value), "the error does not name the scenario"
    assert ran == [], f"cases {ran} ran before the bad scenario was reported"


# --------------------------------------------------------------------------------------------------
# warm start along the range axis
# --------------------------------------------------------------------------------------------------

WARM_STUDY = STUDY.replace("    seed: 3\n", "    seed: 3\n    warm_start: true\n")


def test_warm_start_links_each_ga_case_to_its_next_longer_increment(tmp_path):
    """Each GA scenario's shorter increment starts from its longer one; the longest and the NSGA-II
    scenario's cases start as configured; the linked cases stay in one task whatever the workers."""
    study = load_study(write(tmp_path, "warm.yaml", WARM_STUDY))
    cases = expand(study)
    links = {(c.scenario, c.increment): c.warm_from for c in cases}
    index = {(c.scenario, c.increment): c.index for c in cases}
    assert links == {("co2", 1): index["co2", 3], ("co2", 3): None, ("mass", 1): index["mass", 3],
                     ("mass", 3): None, ("front", 1): None, ("front", 3): None}
    tasks = study_execute_module.plan_tasks(cases, 4, lambda case: 1181)
    for task in tasks:
        order = [c.index for c in task]
        assert all(c.warm_from is None or c.warm_from in order[:position] for position, c in enumerate(task))
    assert all(c.warm_from is None for c in expand(load_study(write(tmp_path, "cold.yaml", STUDY))))


@pytest.mark.slow
def test_a_warm_started_study_is_the_same_on_two_workers_and_on_resume(tmp_path):
    """Warm-started cases give the same tables serially, on two workers, and when a run is resumed with
    the longer increment finished and the shorter not (its start read from the finished case's result)."""
    text = WARM_STUDY[:WARM_STUDY.index("      - name: mass")]        # the co2 scenario alone
    study = load_study(write(tmp_path, "warm.yaml", text))

    def tables(folder: Path) -> dict[str, pd.DataFrame]:
        return {name: pd.read_csv(folder / f"{name}.csv") for name in ("transitions", "convergence")}

    run_study(study, tmp_path / "serial", workers=1, quiet=True)
    run_study(study, tmp_path / "parallel", workers=2, quiet=True)
    reference = tables(tmp_path / "serial")
    assert_same_tables(tables(tmp_path / "parallel"), reference)
    shorter = next(c for c in expand(study) if c.warm_from is not None)
    checkpoints = tmp_path / "serial" / "checkpoints"
    start = json.loads((checkpoints / f"case-{shorter.warm_from:04d}" / "result.json").read_text())["population"]
    assert np.array(start).shape == (3 * 3 * 2, 5)
    (checkpoints / f"case-{shorter.index:04d}" / "result.json").unlink()
    assert main(["study", str(tmp_path / "warm.yaml"), "--resume", str(tmp_path / "serial"), "--quiet"]) == 0
    assert_same_tables(tables(tmp_path / "serial"), reference)
