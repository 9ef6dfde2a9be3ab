"""Where Numba caches flexrail's kernels: a path inside the cache folder that does not depend on where
flexrail is installed, and the hash of all flexrail sources as the freshness stamp (flexrail._numba_cache).

Numba's own locators key a cache by the source file's absolute folder, so a cache compiled in the build
folder of a wheel would not be found in site-packages. :class:`FlexrailLocator` files a function of
``flexrail/solver/kernel.py`` under ``$FLEXRAIL_NUMBA_DIR/solver/kernel/`` and stamps it with
``$FLEXRAIL_SOURCE_STAMP``; Numba checks the rest (its version, the Python version, the CPU and its
features, the argument types) as it always does, and compiles again when any differs. Functions outside
the flexrail package get ``None`` (the next locator of ``NUMBA_CACHE_LOCATOR_CLASSES`` takes them), and so
does everything when ``NUMBA_CACHE_DIR`` is not the folder flexrail chose (a user's or a benchmark's own
cache folder, also in a subprocess that inherited flexrail's variables): Numba's locators then serve it.
"""

from __future__ import annotations

import os
from pathlib import Path

from numba.core.caching import _CacheLocator

PACKAGE = Path(__file__).resolve().parent


class FlexrailLocator(_CacheLocator):
    def __init__(self, py_func, parts: tuple[str, ...], root: str, stamp: str):
        self._lineno = py_func.__code__.co_firstlineno
        self._cache_path = os.path.join(root, *parts)
        self._stamp = stamp

    def get_cache_path(self) -> str:
        return self._cache_path

    def get_source_stamp(self) -> str:
        return self._stamp

    def get_disambiguator(self) -> str:
        return str(self._lineno)

    @classmethod
    def from_function(cls, py_func, py_file):
        from numba.core import config

        from flexrail._numba_cache import own_kernel_root

        root = own_kernel_root(config.CACHE_DIR)
        if root is None:
            return None
        try:
            parts = Path(py_file).resolve().relative_to(PACKAGE).with_suffix("").parts
        except (ValueError, OSError):
            return None
        self = cls(py_func, parts, str(root), os.environ["FLEXRAIL_SOURCE_STAMP"])
        try:
            self.ensure_cache_path()
        except OSError:
            return None
        return self
