"""The time-step kernels are compiled without Numba's reference counting (flexrail._jit.NO_NRT).

What must hold: every kernel of the time loop has the option (one left with reference counting costs its
arrays' atomic increments on every call, about a third of a step when it was the whole loop; the benchmark
shows it, no test asserts timing); a kernel without it gives the same numbers as with it; and an error
raised inside one still reaches the caller as a Python exception with its message.
"""

import importlib

import numpy as np
import pytest
from numba import njit
from numba.core.cpu import CPUTargetOptions
from numba.core.registry import CPUDispatcher

from flexrail._jit import NO_NRT

# the modules of the time loop's call tree (flexrail.solver.kernel.run_chunk and what it calls)
LOOP_MODULES = ("flexrail.solver.kernel", "flexrail.solver.wheel_rail", "flexrail.solver.integrators",
                "flexrail.track.kernels", "flexrail.track.residual", "flexrail.track.fft", "flexrail.contact.creep",
                "flexrail.contact.kalker", "flexrail.contact.hertz", "flexrail.contact.table",
                "flexrail.curve.kernel", "flexrail.excitation.rails", "flexrail.excitation.defects",
                "flexrail.vehicle.dummy", "flexrail.vehicle.yaw_damper", "flexrail.vehicle.layout")
# compiled functions of those modules that run only while a model is built (they allocate)
BUILD_ONLY = {"flexrail.contact.table._fill"}


def test_the_option_exists_in_this_numba():
    # the option the kernels rely on for their speed; if a Numba drops it NO_NRT is empty and they compile
    # with reference counting (same results), and this test says so
    assert hasattr(CPUTargetOptions, "_nrt")
    assert NO_NRT == {"_nrt": False}


def test_every_kernel_of_the_loop_is_compiled_without_reference_counting():
    found, counted = [], []
    for name in LOOP_MODULES:
        mod = importlib.import_module(name)
        for attr, obj in vars(mod).items():
            if isinstance(obj, CPUDispatcher) and obj.py_func.__module__ == name:
                qual = f"{name}.{attr}"
                if qual in BUILD_ONLY:
                    continue
                found.append(qual)
                if obj.targetoptions.get("_nrt", True):
                    counted.append(qual)
    assert "flexrail.solver.kernel.run_chunk" in found and "flexrail.solver.wheel_rail.wheel_rail_forces" in found
    assert counted == []


def test_kernels_give_the_same_numbers_with_reference_counting():
    # the wheel loads' field at the pads (loops over wheels and residues, views, a call), the pad elements and
    # the foundation of a real track model on random state: the kernels as the loop compiles them against the
    # same sources compiled with Numba's defaults, bit for bit (the option changes only the bookkeeping of
    # references, not one floating-point operation)
    import flexrail
    from flexrail.track import kernels as TK
    from flexrail.track.model import build_track, new_track_work

    model = build_track(flexrail.load_config().track)
    rng = np.random.default_rng(3)
    q, qd = rng.normal(size=model.n_dof) * 1e-4, rng.normal(size=model.n_dof) * 1e-2
    wx = np.array([3.1, 3.1, 5.6, 5.6])
    wr = np.array([0, 1, 0, 1], dtype=np.int64)
    fz, fy = rng.normal(size=4) * 1e4 + 6e4, rng.normal(size=4) * 1e3
    variants = [(TK.wheel_field, TK._seat_kinematics, TK._pad_elements, TK._foundation)]
    variants.append(tuple(njit(**{k: v for k, v in f.targetoptions.items() if k not in ("_nrt", "nopython")})(f.py_func)
                          for f in variants[0]))
    out = []
    for field, seat, elements, foundation in variants:
        tw = new_track_work(model)
        TK.set_wheel_loads(model, tw, fz, fy, np.zeros(4), 0.0)
        TK.set_wheel_loads(model, tw, 1.01 * fz, fy, np.zeros(4), 1e-4)
        acc = np.zeros(model.n_dof)
        field(model, tw, wx, wr, 83.3, 1e-4)
        seat(model, tw, q, qd)
        elements(model, tw, q, qd)
        foundation(model, tw, q, qd, acc)
        out.append((tw.wres.copy(), tw.wrate.copy(), tw.seat.copy(), tw.force.copy(), acc))
    assert all(f.targetoptions.get("_nrt", True) for f in variants[1])  # these counted references
    assert np.max(np.abs(out[0][1])) > 0.0 and np.max(np.abs(out[0][4])) > 0.0
    for a, b in zip(*out):
        assert np.array_equal(a, b)


def test_an_error_inside_a_kernel_reaches_the_caller():
    # set_wheel_loads refuses more wheels than the track's work keeps; the error is raised in compiled code
    # without reference counting and must arrive as a ValueError with its message
    import flexrail
    from flexrail.track.kernels import set_wheel_loads
    from flexrail.track.model import N_WHEEL, build_track, new_track_work

    model = build_track(flexrail.load_config().track)
    tw = new_track_work(model)
    n = N_WHEEL + 1
    with pytest.raises(ValueError, match="more wheels than the track work keeps"):
        set_wheel_loads(model, tw, np.ones(n), np.zeros(n), np.zeros(n), 0.0)
