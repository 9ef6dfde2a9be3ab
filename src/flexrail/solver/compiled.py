"""Whether the time loop's compiled code is already in the Numba cache (a message before a first run).

A run with an empty Numba cache first compiles every kernel (``benches/bench_compile.py``; about
25-30 s on a desktop CPU, once per flexrail version: the cache folder is keyed by the sources,
flexrail/_numba_cache.py). ``flexrail run`` says so before it goes quiet for that long.
"""

from __future__ import annotations

import os

FIRST_RUN_MESSAGE = ("flexrail: first run of this flexrail version: compiling the simulation kernels into the Numba "
                     "cache (about 40 s, once; `flexrail warmup` does it ahead of time)")


def kernels_cached() -> bool | None:
    """True if the time loop (``solver.kernel.run_chunk``) has an entry in its Numba cache, False if
    it has none, None if that cannot be told (a Numba without the cache layout this reads). With flexrail's
    cache folder this is a look at the folder (no import of Numba or the kernels: a sweep's driver asks it)."""
    from flexrail._numba_cache import time_loop_cached

    known = time_loop_cached()
    if known is not None:
        return known
    from flexrail.solver.kernel import run_chunk

    try:
        index = run_chunk._cache._cache_file._index_path  # Numba's FunctionCache -> IndexDataCacheFile
    except AttributeError:
        return None
    return os.path.isfile(index)


def first_run_message() -> str | None:
    """:data:`FIRST_RUN_MESSAGE` when the kernels are known not to be cached, else None."""
    return FIRST_RUN_MESSAGE if kernels_cached() is False else None
