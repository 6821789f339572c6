"""The kernel cache (:mod:`topsize.kernels.cache`): one that cannot be used (TOPSIZE_CACHE_DIR) gives a
temporary cache with one warning naming the variable, never an OSError from mkdir or numba's cache writer;
writing a kernel prunes the kernels it replaces and keeps the cache under its size bound; ``topsize
topologies show NAME --kernel`` shows where a topology's kernels are."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from collections import namedtuple
from pathlib import Path

import pytest

from topsize.cli import main
from topsize.errors import TopsizeError
from topsize.kernels import cache, loader

Usage = namedtuple("Usage", "total used free")


@pytest.fixture
def fresh(monkeypatch):
    """cache_dir() chooses again and kernels load again (and whatever it sets in the environment is undone
    afterwards)."""
    monkeypatch.setattr(cache, "_CACHE", [])
    monkeypatch.setattr(loader, "_LOADED", {})
    monkeypatch.setenv(cache.CACHE_ENV, os.environ.get(cache.CACHE_ENV, ""))


def _chosen(capsys) -> tuple[str, str]:
    folder = cache.cache_dir()
    err = capsys.readouterr().err
    assert cache.cache_dir() == folder and capsys.readouterr().err == ""   # chosen once, warned once
    return str(folder), err


def test_a_usable_cache_is_used_without_a_word(fresh, tmp_path, monkeypatch, capsys):
    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path / "cache"))
    folder, err = _chosen(capsys)
    assert folder == str(tmp_path / "cache" / "kernels") and err == ""
    assert os.listdir(folder) == []           # the probe file is gone


@pytest.mark.parametrize("kind", ["not a directory", "full"])
def test_an_unusable_cache_falls_back_to_a_temporary_one_with_one_warning(kind, fresh, tmp_path, monkeypatch, capsys):
    if kind == "not a directory":
        target = tmp_path / "a-file"
        target.write_text("mine", encoding="utf-8")
        reason = "Not a directory"
    else:
        target = tmp_path / "cache"
        real = cache.shutil.disk_usage
        monkeypatch.setattr(cache.shutil, "disk_usage", lambda p: Usage(10**9, 10**9 - 10**6, 10**6)
                            if str(p).startswith(str(target)) else real(p))
        reason = "1 MB free, at least 64 MB needed"
    monkeypatch.setenv(cache.CACHE_ENV, str(target))
    folder, err = _chosen(capsys)
    assert err.startswith("warning: ") and err.count("\n") == 1 and reason in err and "TOPSIZE_CACHE_DIR" in err
    assert folder in err and not folder.startswith(str(target)) and os.path.isdir(folder)
    assert str(cache.configured_cache_dir()) == folder     # worker processes started later use it too
    if kind == "not a directory":
        assert target.read_text(encoding="utf-8") == "mine"
    else:
        assert os.listdir(target / "kernels") == []    # nothing half-written left behind


def test_no_usable_folder_at_all_is_one_clear_error(fresh, tmp_path, monkeypatch):
    monkeypatch.setattr(cache, "unusable", lambda folder: "Read-only file system")
    with pytest.raises(TopsizeError, match="set TOPSIZE_CACHE_DIR to a writable folder"):
        cache.cache_dir()


@pytest.mark.slow
def test_simulate_with_a_cache_that_is_a_file_runs_and_warns_once(tmp_path):
    target = tmp_path / "a-file"
    target.write_text("mine", encoding="utf-8")
    env = {**os.environ, cache.CACHE_ENV: str(target)}
    done = subprocess.run([sys.executable, "-m", "topsize.cli", "simulate", "-t", "ev", "-s", "motor_kw=80",
                           "-s", "battery_kwh=40", "--json"], env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)
    warnings = [line for line in done.stderr.splitlines() if line.startswith("warning:")]
    assert len(warnings) == 1 and "TOPSIZE_CACHE_DIR" in warnings[0] and "Traceback" not in done.stderr
    assert all(line.startswith(("warning:", "note:")) for line in done.stderr.splitlines() if line.strip())
    assert target.read_text(encoding="utf-8") == "mine"


def _kernel(identity: str, text: str, kind: str = "cycle"):
    return loader.Kernel.of(kind, identity, f"topsize_{kind}_test", f"# a kernel\nVALUE = {text!r}\n")


def _compiled(path, *functions):
    """Files named as numba names its index and code of ``path``'s functions."""
    folder = path.parent / "__pycache__"
    folder.mkdir(exist_ok=True)
    for function in functions:
        for suffix in ("py311.nbi", "py311.1.nbc"):
            (folder / f"{path.stem}.{function}-3.{suffix}").write_bytes(b"x" * 1000)
    return sorted(folder.iterdir())


def _age(path, minutes: float) -> None:
    stamp = time.time() - 60 * minutes
    os.utime(path, (stamp, stamp))


def test_writing_a_kernel_prunes_the_ones_it_replaces_and_their_compiled_files(fresh, tmp_path, monkeypatch):
    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path / "cache"))
    old, other = _kernel("electric-em-battery-none", "old"), _kernel("engine-ice-fuel_tank-none", "other")
    old_files = _compiled(loader.write(old), "run_batch", "respond")
    _age(old.path, 60)
    other_files = [loader.write(other), *_compiled(other.path, "run_batch")]
    _age(other.path, 60)
    young = _kernel("electric-em-battery-none", "being compiled by another process")
    young_files = [loader.write(young), *_compiled(young.path, "run_batch")]
    orphan = old.path.parent / "__pycache__" / "topsize_cycle_test_0123456789abcdef0123.run_batch-3.py311.nbi"
    orphan.write_bytes(b"left by a kernel whose source is gone")
    new = _kernel("electric-em-battery-none", "new")
    assert new.module != old.module and new.path.parent == old.path.parent
    path = loader.write(new)
    assert path.read_text(encoding="utf-8") == new.source
    assert path.parent == tmp_path / "cache" / "kernels" / "cycle" / "electric-em-battery-none"
    assert not any(p.exists() for p in [old.path, *old_files, orphan])   # the replaced kernel, compiled or not
    assert all(p.exists() for p in other_files + young_files)           # another kernel; a kernel just written
    assert cache.compiled_files(path) == [] and cache.compiled_files(other.path) == other_files[1:]
    _age(young.path, 60)
    assert loader.load("cycle", "electric-em-battery-none", lambda: new).VALUE == "new"
    assert not any(p.exists() for p in young_files) and path.exists()   # pruned at the next load once idle


def test_the_cache_is_kept_under_its_bound_least_recently_used_first(fresh, tmp_path, monkeypatch):
    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path / "cache"))
    root = tmp_path / "cache" / "kernels"
    kernels = [_kernel(f"arrangement-{k}", "x", kind) for k, kind in enumerate(("cycle", "performance", "cycle"))]
    for age, kernel in zip((90, 30, 60), kernels):      # minutes since each was last used
        _compiled(loader.write(kernel), "run_batch")
        cache.mark_used(kernel.path.parent)
        _age(kernel.path.parent / cache.USED, age)
    legacy = root / "topsize_kernel_electric_0123456789abcdef0123.py"     # the flat layout of older versions
    legacy.write_text("old", encoding="utf-8")
    each = sum(p.stat().st_size for p in kernels[0].path.parent.rglob("*") if p.is_file())
    monkeypatch.setattr(cache, "MAX_CACHE_BYTES", 3 * each)
    newest = _kernel("arrangement-3", "x")
    loader.write(newest)
    kept = {p.parent.name: p.exists() for p in (k.path for k in (*kernels, newest))}
    assert kept == {"arrangement-0": False, "arrangement-1": True, "arrangement-2": True, "arrangement-3": True}
    assert not legacy.exists()
    assert sum(p.stat().st_size for p in root.rglob("*") if p.is_file()) <= 3 * each
    cache.mark_used(kernels[2].path.parent)              # in use now: kept even over the bound
    monkeypatch.setattr(cache, "MAX_CACHE_BYTES", 0)
    loader.write(_kernel("arrangement-4", "x"))
    assert [k.path.exists() for k in (kernels[1], kernels[2], newest)] == [False, True, True]


def test_topologies_show_kernel_gives_the_paths_and_source_of_both_kernels(fresh, tmp_path, monkeypatch, capsys):
    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path / "cache"))
    assert main(["topologies", "show", "series-phev", "--kernel", "--json"]) == 0
    kernels = {k["kind"]: k for k in json.loads(capsys.readouterr().out)["kernels"]}
    assert set(kernels) == {"cycle", "performance"}
    for kind, entry in kernels.items():
        path = Path(entry["path"])
        assert path.is_file() and path.parent.parent == tmp_path / "cache" / "kernels" / kind
        assert entry["compiled"] == [] and "source" not in entry      # not run yet; --json carries paths only
    assert main(["topologies", "show", "series-phev", "--kernel"]) == 0
    out = capsys.readouterr().out
    for kind, entry in kernels.items():
        assert f"{kind} kernel: {entry['path']}" in out
        assert Path(entry["path"]).read_text(encoding="utf-8") in out    # the whole source
    assert "def run_batch(" in out and "def figures_batch(" in out


# A child that simulates designs of two topologies and reports how often numba refreshed a target context and
# the metrics' bytes; "refreshed" refreshes the context first, as numba's own cache loader does.
_LOAD_CHILD = r"""
import json, sys
from numba.core import base
calls = []
real = base.BaseContext.refresh
base.BaseContext.refresh = lambda self: (calls.append(1), real(self))[1]
if sys.argv[1] == "refreshed":
    from numba.core.registry import cpu_target
    cpu_target.target_context.refresh()
    calls.clear()
from topsize.simulate import simulate
table = simulate("thesis-e-segment", "nedc", [{"topology": "ev", "motor_kw": 60, "battery_kwh": 30},
                                                {"topology": "ev", "motor_kw": 15, "battery_kwh": 8},
                                                {"topology": "cv", "engine_l": 1.6, "tank_l": 50}])
numbers = table.select_dtypes("number")
print(json.dumps({"refreshes": len(calls), "columns": list(numbers.columns), "bytes": numbers.to_numpy().tobytes().hex(),
                  "reasons": table["reason"].tolist()}))
"""


def _load_child(mode: str) -> dict:
    done = subprocess.run([sys.executable, "-c", _LOAD_CHILD, mode], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def test_a_compiled_kernel_loads_without_a_refresh_and_runs_as_after_one():
    """A kernel whose compiled code is in the cache loads it without numba's refresh of the target context
    (the 0.35 s of a warm run that only compiling needs) and gives the metrics, bit for bit, that the same
    code gives once the context is refreshed as numba's own loader does; a refresh that came back (a
    dispatcher of the kernel left on numba's path) or a load that ran different code fails this."""
    _load_child("plain")   # compiles the two kernels when this session has not yet
    quick, refreshed = _load_child("plain"), _load_child("refreshed")
    assert quick["refreshes"] == 0 and refreshed["refreshes"] == 0
    assert quick == refreshed
    assert quick["reasons"][0] == "" and quick["reasons"][1] != ""   # a feasible design and a failing one


def test_a_kernel_load_that_fails_takes_numbas_own_path(monkeypatch):
    """When the quick load fails (a numba whose cache works otherwise), the load goes numba's way: the
    context refreshed, the compiled code loaded all the same."""
    from numba.core.caching import Cache
    from numba.core.registry import cpu_target

    from topsize.kernels.cycle import kernel_for
    from topsize.topologies import load_topology

    module = kernel_for(load_topology("ev"))
    dispatcher = module.run_batch
    assert type(dispatcher._cache) is loader.KernelCache
    failed, refreshed = [], []
    real_load = Cache._load_overload

    def first_fails(self, sig, ctx):
        if not failed:
            failed.append(sig)
            raise RuntimeError("a numba whose cache differs")
        return real_load(self, sig, ctx)

    monkeypatch.setattr(Cache, "_load_overload", first_fails)
    context = cpu_target.target_context
    real_refresh = type(context).refresh
    monkeypatch.setattr(type(context), "refresh", lambda self: refreshed.append(1) or real_refresh(self))
    signature = next(iter(dispatcher.overloads), None)
    if signature is None:   # not yet called in this process: any batch's signature does
        from topsize.simulate import simulate
        simulate("thesis-e-segment", "nedc", [{"topology": "ev", "motor_kw": 60, "battery_kwh": 30}])
        signature = next(iter(dispatcher.overloads))
        failed.clear()
        refreshed.clear()
    loaded = dispatcher._cache.load_overload(signature, context)
    assert failed and refreshed and loaded is not None
    assert loaded.signature.args == dispatcher.overloads[signature].signature.args
