"""Where Numba keeps its compiled-function cache (``cache=True``), set before Numba is imported.

Numba caches next to the sources (``__pycache__``) when that folder is writable (a source checkout,
an editable or user install) and otherwise in its user-wide folder (``~/.cache/numba``). When neither
is writable (a read-only site-packages and home, e.g. a container), every run would compile again
(about 30-50 s); then ``NUMBA_CACHE_DIR`` is pointed at flexrail's cache folder, or a temporary one.
A ``NUMBA_CACHE_DIR`` set by the user always wins. Only the standard library is imported here.

Numba invalidates a cached function only when its own source file changes, not when a function
it calls (inlined from another module) does; a stale kernel then runs old physics silently. So
flexrail keeps its Numba cache in ``<cache>/numba/<hash of all flexrail sources>``
(``$FLEXRAIL_CACHE_DIR`` or ``~/.cache/flexrail``): any source change starts a fresh cache. Old
folders can be deleted at any time.

flexrail's own kernels are placed there by :class:`flexrail._numba_locator.FlexrailLocator` (through
Numba's ``NUMBA_CACHE_LOCATOR_CLASSES``): under their path inside the package and stamped with the
sources' hash, not with their absolute path, so a cache compiled from the same sources anywhere is
valid here. ``pip install .`` compiles the kernels while it builds the wheel and ships that cache in
the package (``flexrail/_kernels/<hash>``, setup.py); the first import copies it into the cache
folder, so the first run does not compile (docs/validation/performance.md).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def _writable(folder: Path) -> bool:
    """``folder`` exists and is writable, or could be created in a writable parent."""
    for f in (folder, *folder.parents):
        if f.exists():
            return os.access(f, os.W_OK | os.X_OK)
    return False


def fallback_dir() -> Path | None:
    """The folder to give Numba, or None when its own choice works."""
    package = Path(__file__).resolve().parent
    if _writable(package / "solver" / "__pycache__"):
        return None
    xdg = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    if _writable(Path(xdg) / "numba"):
        return None  # Numba's user-wide locator
    base = os.environ.get("FLEXRAIL_CACHE_DIR")
    for candidate in ([Path(base) / "numba"] if base else []) + [Path(tempfile.gettempdir()) / f"flexrail-numba-{os.getuid()}"]:
        if _writable(candidate):
            return candidate
    return None


def source_stamp() -> str:
    """Hash of every flexrail source file: Numba checks only a cached function's own file, so a
    kernel whose callee in another module changed would otherwise load stale machine code."""
    import hashlib

    h = hashlib.sha256()
    package = Path(__file__).resolve().parent
    for f in sorted(package.rglob("*.py")):
        h.update(str(f.relative_to(package)).encode())
        h.update(f.read_bytes())
    return h.hexdigest()[:16]


LOCATORS = ("flexrail._numba_locator.FlexrailLocator,UserProvidedCacheLocator,InTreeCacheLocator,"
            "UserWideCacheLocator,IPythonCacheLocator,ZipCacheLocator")  # flexrail's first, then Numba's own
SHIPPED = "_kernels"  # package folder of the cache compiled at install (setup.py)


def _has_time_loop(folder: Path) -> bool:
    """``folder`` (a flexrail kernel cache) holds the time loop's index: the kernels were compiled there."""
    return any((folder / "solver" / "kernel").glob("kernel.run_chunk-*.nbi"))


def own_kernel_root(cache_dir: str | None) -> Path | None:
    """flexrail's kernel folder when flexrail's locator serves this process (``cache_dir``: Numba's cache
    folder, the one :func:`configure` chose), else None (a ``NUMBA_CACHE_DIR`` of one's own)."""
    root, stamp = os.environ.get("FLEXRAIL_NUMBA_DIR"), os.environ.get("FLEXRAIL_SOURCE_STAMP")
    if not root or not stamp or not cache_dir or Path(root).parent != Path(cache_dir):
        return None
    return Path(root)


def time_loop_cached() -> bool | None:
    """Whether flexrail's kernel cache of this process holds the time loop, told without importing Numba;
    None when flexrail's locator is not in use."""
    root = own_kernel_root(os.environ.get("NUMBA_CACHE_DIR"))
    return None if root is None else _has_time_loop(root)


def install_shipped(stamp: str, target: Path, shipped_root: Path | None = None) -> bool:
    """Copy the kernel cache shipped in the package for these sources (``flexrail/_kernels/<stamp>``) into
    ``target`` unless it holds the time loop's index already; True when it copied."""
    import shutil

    root = Path(__file__).resolve().parent / SHIPPED if shipped_root is None else Path(shipped_root)
    shipped = root / stamp
    if not shipped.is_dir() or _has_time_loop(target):
        return False
    try:
        shutil.copytree(shipped, target, dirs_exist_ok=True)
    except OSError:
        return False
    return True


def configure() -> None:
    """Point Numba's cache at a folder keyed by the sources' hash, with flexrail's locator, and bring in
    the kernels compiled at install (see module docs). A ``NUMBA_CACHE_DIR`` set by the user wins."""
    if "NUMBA_CACHE_DIR" in os.environ or "numba" in __import__("sys").modules:
        return
    base = os.environ.get("FLEXRAIL_CACHE_DIR")
    xdg = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    candidates = ([Path(base)] if base else []) + [Path(xdg) / "flexrail",
                                                   Path(tempfile.gettempdir()) / f"flexrail-{os.getuid()}"]
    stamp = source_stamp()
    for c in candidates:
        if _writable(c / "numba"):
            folder = c / "numba" / stamp
            os.environ["NUMBA_CACHE_DIR"] = str(folder)
            os.environ["FLEXRAIL_NUMBA_DIR"] = str(folder / "flexrail")
            os.environ["FLEXRAIL_SOURCE_STAMP"] = stamp
            os.environ.setdefault("NUMBA_CACHE_LOCATOR_CLASSES", LOCATORS)
            install_shipped(stamp, folder / "flexrail")
            return
    folder = fallback_dir()
    if folder is not None:
        os.environ["NUMBA_CACHE_DIR"] = str(folder)
