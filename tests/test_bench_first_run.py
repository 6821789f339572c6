"""``topsize bench --first-run``: the child runs with caches of its own that start empty, its answer is
read from its JSON, and a failing child is reported with its exit code (the child is replaced by a small
script here; the real first run is timed by the benchmark, not by the tests)."""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import pytest

from topsize.bench import first_run
from topsize.errors import TopsizeError

REPORT_CACHES = """
import json, os, sys
kernels, numba = os.environ["TOPSIZE_CACHE_DIR"], os.environ["NUMBA_CACHE_DIR"]
print(json.dumps({"evaluations": 123, "seconds": 0.25, "kernels": kernels, "numba": numba,
                  "kernels_exist": os.path.exists(kernels), "numba_exist": os.path.exists(numba),
                  "cwd": os.getcwd()}))
"""


def test_the_child_gets_new_empty_caches_and_its_answer_is_read(monkeypatch, tmp_path):
    monkeypatch.setenv("TOPSIZE_CACHE_DIR", str(tmp_path / "warm-kernels"))
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "warm-numba"))
    seen = {}
    real_run = first_run.subprocess.run

    def run(command, **kwargs):
        done = real_run(command, **kwargs)
        seen.update(json.loads(done.stdout))
        return done

    monkeypatch.setattr(first_run, "first_run_command", lambda: [sys.executable, "-c", REPORT_CACHES])
    monkeypatch.setattr(first_run.subprocess, "run", run)
    result = first_run.measure_first_run()
    assert result["designs"] == 123 and result["optimisation_seconds"] == 0.25
    assert result["seconds"] > 0 and result["target_seconds"] == first_run.TARGET_SECONDS
    assert not seen["kernels_exist"] and not seen["numba_exist"]
    assert Path(seen["kernels"]).parent == Path(seen["numba"]).parent == Path(seen["cwd"])
    assert not str(seen["kernels"]).startswith(str(tmp_path))
    assert not Path(seen["cwd"]).exists()   # the temporary folder is gone afterwards


def test_a_failing_child_is_reported_with_its_exit_code(monkeypatch):
    monkeypatch.setattr(first_run, "first_run_command",
                        lambda: [sys.executable, "-c", "import sys; sys.stderr.write('no kernel'); sys.exit(3)"])
    with pytest.raises(TopsizeError, match=r"exit code 3: no kernel"):
        first_run.measure_first_run()


def test_the_command_is_the_console_script_beside_the_interpreter_when_there_is_one():
    command = first_run.first_run_command()
    assert command[-2:] == ["optimise", "--json"]
    script = Path(sys.executable).parent / "topsize"
    if script.exists() and os.access(script, os.X_OK):
        assert command[0] == str(script)
    else:
        assert command[:3] == [sys.executable, "-m", "topsize"]


@pytest.mark.parametrize("extra", [["--study", "thesis-ch5"], ["--fronts"], ["-t", "ev"], ["--performance"],
                                   ["--controller", "dp"], ["--workers", "2"]])
def test_options_the_first_run_would_ignore_are_refused(extra, capsys):
    from topsize.cli import main

    assert main(["bench", "--first-run", *extra]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: bench --first-run:") and extra[0].lstrip("-") in err
    assert err.count("\n") == 1
