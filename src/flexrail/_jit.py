"""Compilation options of flexrail's time-step kernels.

The kernels allocate nothing (they write into the run's preallocated Data, flexrail.solver.state), so they
are compiled without Numba's reference counting of arrays (``NO_NRT``). With it, a compiled function that
is called takes a reference to every array among its arguments, tuples included, and drops it on return:
two calls to an atomic operation per array, and the track model and work alone hold about 35 arrays. That
was about a third of a time step (docs/validation/performance.md, session 7), for bookkeeping a kernel does
not need: the arrays it reads and writes are owned by the caller for the whole call, and it returns no array.
A kernel that tried to allocate would not compile without it (Numba refuses), so the option also enforces
the rule. Numba's target option ``_nrt`` (numba.core.options.TargetOptions) turns it off; where a Numba
lacks the option the kernels compile as before, with the same results (tests/solver/test_compiled.py).
"""

from __future__ import annotations

from numba.core.cpu import CPUTargetOptions

NO_NRT: dict = {"_nrt": False} if hasattr(CPUTargetOptions, "_nrt") else {}
