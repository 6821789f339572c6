"""The kernel cache: where generated kernels and numba's compiled code of them are kept, and its pruning.

Location: ``$TOPSIZE_CACHE_DIR/kernels``, else ``$XDG_CACHE_HOME/topsize/kernels``, else
``~/.cache/topsize/kernels``; a temporary folder, with one warning, when that one cannot be written or is
nearly full. Layout, one folder per kernel (its kind and the topology parts it is generated for)::

    kernels/<kind>/<identity>/<module>.py            the generated source, <module> ending in its digest
    kernels/<kind>/<identity>/__pycache__/<module>.*  numba's index and compiled code of it
    kernels/<kind>/<identity>/.used                   touched at every load (least recently used first out)
    kernels/imports.json                               the import statements of the texts the digest lines
                                                       read (topsize.kernels.digest), by the texts' hashes

Loading a kernel removes the other sources of its folder and numba's files of them (:func:`prune_folder`):
an edited component or template leaves no stale kernel behind. Writing one also brings the cache back under
:data:`MAX_CACHE_BYTES`, removing whole kernel folders, the least recently used first, and the flat files
of the older layout (``kernels/topsize_*.py``) (:func:`bound_cache`). Neither touches a kernel written or
used in the last :data:`GRACE_S` seconds, which another process (of another checkout, say) may be
compiling: numba cannot save code whose source file is gone.
"""

from __future__ import annotations

import atexit
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

from topsize.errors import TopsizeError

CACHE_ENV = "TOPSIZE_CACHE_DIR"
MIN_FREE_BYTES = 64 * 1024**2
"""Free space a kernel cache needs (numba's index and data of one kernel take 1-10 MB): a fuller one
would fail inside numba's cache writer and leave a partial ``.nbi`` behind."""
MAX_CACHE_BYTES = 512 * 1024**2
"""The size the cache is brought back under when a kernel is written (some 50 to 500 kernels)."""
GRACE_S = 600.0
"""How recent a kernel's source or use keeps it from pruning (a compilation takes well under this)."""
USED = ".used"
COMPILED = "__pycache__"
_CACHE: list[Path] = []   # the folder in use, once chosen


def configured_cache_dir() -> Path:
    """The kernel cache the environment asks for (see the module docstring)."""
    base = os.environ.get(CACHE_ENV) or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"), "topsize")
    return Path(base) / "kernels"


def cache_dir() -> Path:
    """The kernel cache in use: the configured one if a file can be written there and it has
    :data:`MIN_FREE_BYTES` free, else (with one warning naming ``TOPSIZE_CACHE_DIR``) a temporary
    folder for this process, which its worker processes inherit; a :class:`TopsizeError` if neither
    can be written."""
    if _CACHE:
        return _CACHE[0]
    configured = configured_cache_dir()
    fault = unusable(configured)
    if fault is None:
        _CACHE.append(configured)
        return configured
    base = Path(tempfile.mkdtemp(prefix="topsize-kernels-"))
    fallback = base / "kernels"   # what configured_cache_dir() gives a worker process started with base
    second = unusable(fallback)
    if second is not None:
        raise TopsizeError(f"the kernel cache {configured} cannot be used ({fault}), nor a temporary folder "
                           f"({fallback}: {second}); set {CACHE_ENV} to a writable folder with "
                           f"{MIN_FREE_BYTES // 1024**2} MB free.")
    print(f"warning: the kernel cache {configured} cannot be used ({fault}); compiling into the temporary "
          f"folder {fallback} for this run (kernels are compiled again next time). Set {CACHE_ENV} to a "
          f"writable folder to keep them.", file=sys.stderr)
    os.environ[CACHE_ENV] = str(base)
    atexit.register(shutil.rmtree, base, ignore_errors=True)
    _CACHE.append(fallback)
    return fallback


def unusable(folder: Path) -> str | None:
    """Why compiled kernels cannot be kept in ``folder`` (None: they can)."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = tempfile.NamedTemporaryFile(dir=folder, prefix=".probe-", delete=True)
        probe.write(b"topsize")
        probe.flush()
        probe.close()
        free = shutil.disk_usage(folder).free
    except OSError as error:
        return error.strerror or str(error)
    if free < MIN_FREE_BYTES:
        return f"{free / 1024**2:.0f} MB free, at least {MIN_FREE_BYTES // 1024**2} MB needed"
    return None


def kernel_folder(kind: str, identity: str) -> Path:
    """The folder of one kernel: ``<cache>/<kind>/<identity>``."""
    return cache_dir() / kind / identity


def compiled_files(source: Path) -> list[Path]:
    """Numba's index and code files of the generated module at ``source`` (``<module>.<function>-...``)."""
    folder = source.parent / COMPILED
    if not folder.is_dir():
        return []
    return sorted(p for p in folder.iterdir() if p.name.startswith(f"{source.stem}."))


def mark_used(folder: Path) -> None:
    """Record that the kernel of ``folder`` was loaded now (what :func:`bound_cache` evicts by)."""
    try:
        (folder / USED).touch()
    except OSError:
        pass   # a cache another process just evicted: the kernel still loads from memory


def prune_folder(source: Path) -> list[Path]:
    """Remove the other generated sources of ``source``'s kernel folder that are older than :data:`GRACE_S`,
    and numba's files of every module whose source is gone; the removed paths."""
    now = time.time()
    removed = [p for p in source.parent.glob("*.py") if p != source and now - _mtime(p) > GRACE_S]
    for path in removed:
        _remove(path)
    folder = source.parent / COMPILED
    if folder.is_dir():
        kept = {p.stem for p in source.parent.glob("*.py")}
        orphans = [p for p in folder.iterdir() if p.name.split(".", 1)[0] not in kept]
        for path in orphans:
            _remove(path)
        removed += orphans
    return removed


def bound_cache(root: Path, keep: Path, limit: int | None = None) -> list[Path]:
    """Remove the files of the older flat layout under ``root``, then, while ``root`` holds more than
    ``limit`` bytes (:data:`MAX_CACHE_BYTES`), the least recently used kernel folder but ``keep`` and those used
    in the last :data:`GRACE_S` seconds; the removed paths."""
    limit = MAX_CACHE_BYTES if limit is None else limit
    removed = [p for p in root.glob("topsize_*.py")]
    if (root / COMPILED).is_dir():
        removed.append(root / COMPILED)
    for path in removed:
        _remove(path)
    idle = time.time() - GRACE_S
    folders = [f for kind in root.iterdir() if kind.is_dir() for f in kind.iterdir()
               if f.is_dir() and f != keep and _last_used(f) < idle]
    sizes = {f: _size(f) for f in folders}
    total = sum(_size(f) for kind in root.iterdir() if kind.is_dir() for f in kind.iterdir() if f.is_dir())
    for folder in sorted(folders, key=_last_used):
        if total <= limit:
            break
        _remove(folder)
        total -= sizes[folder]
        removed.append(folder)
    return removed


def _last_used(folder: Path) -> float:
    marker = folder / USED
    return _mtime(marker) if marker.exists() else _mtime(folder)


def _mtime(path: Path) -> float:
    try:
        return path.stat().st_mtime
    except OSError:   # removed meanwhile by another process
        return 0.0


def _size(folder: Path) -> int:
    total = 0
    for path in folder.rglob("*"):
        try:
            total += path.stat().st_size if path.is_file() else 0
        except OSError:
            pass   # removed meanwhile by another process
    return total


def _remove(path: Path) -> None:
    """Remove a file or folder another process may be removing too."""
    if path.is_dir():
        shutil.rmtree(path, ignore_errors=True)
        return
    try:
        path.unlink(missing_ok=True)
    except OSError:
        pass   # not ours to remove after all (a read-only file): it is only left behind
