"""``build_track``: the cyclic ballasted track as a Numba-friendly NamedTuple of arrays.

State layout (``q``, ``qd``: float64 arrays of length ``n_dof``, SI):

* six rail beams ``b = 3 j + f`` (rail ``j``: 0 left, 1 right; family ``f``: 0 vertical bending
  [w down +], 1 lateral bending [w of the shear centre, right +], 2 torsion [roll, right-handed
  about X]). Beam ``b`` occupies ``q[beam_offset[b] : beam_offset[b] + 2 beam_n[b] + 1]`` as
  ``[a_0, a_1, ..., a_N, b_1, ..., b_N]``: the amplitudes of the mass-normalised modes
  ``W_0``, ``W_n cos(k_n x)`` and ``W_n sin(k_n x)`` (unit modal mass; units sqrt(kg) m).
* foundation: ``q[fnd_offset + c * n_sleepers + i]`` is DOF ``c`` of sleeper ``i`` with
  ``c`` = 0 sleeper vertical [m], 1 sleeper lateral [m], 2 sleeper roll [rad], 3 ballast under the
  left seat [m], 4 ballast under the right seat [m]. Sleeper ``i`` lies at ``x_i = i * spacing``.

The mass matrix is the identity for the rail modes and diagonal for the foundation, so the
accelerations are explicit. The model is read-only; the kernels' scratch lives in a
:class:`TrackWork` of each run (:func:`new_track_work`), so runs may share one model.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from flexrail.config.track import TrackSpec
from flexrail.track.fft import fft_axes
from flexrail.track.foundation import (
    N_CELL, cell_elements, foot_below_shear_centre, head_above_shear_centre, pad_roll_stiffness_factor,
    rail_seat_offsets,
)
from flexrail.track.rail_modes import BeamFamily, bending_family, torsion_family
from flexrail.track.residual import residual_coefficients, residual_tables

N_BEAM = 6
N_SLOT = 4  # wheel positions whose couplings are kept within a step (the 4 wheelsets)
N_WHEEL = 2 * N_SLOT  # wheels whose loads the track keeps for the left-out field at the pads
N_LOAD_HISTORY = 3  # steps of wheel loads kept (kernels.wheel_field: quadratic extrapolation)
FAMILY_NAMES = ("vertical", "lateral", "torsion")


class TrackModel(NamedTuple):
    """Everything the track kernels need; read-only (the scratch is a :class:`TrackWork`)."""

    n_dof: int                  # length of q
    n_sleepers: int             # Ns
    spacing: float              # Ls [m]
    ring_length: float          # L = Ns Ls [m]
    n_max: int                  # largest wave-number index of any beam
    beam_offset: np.ndarray     # (6,) int64, start of each beam in q
    beam_n: np.ndarray          # (6,) int64, highest wave-number index N_b of each beam
    wave_step: float            # 2 pi / L [rad/m]
    shape: np.ndarray           # (6, n_max+1) mass-normalised mode amplitude W_n (0 beyond N_b)
    omega2: np.ndarray          # (6, n_max+1) free-beam omega_n^2 [rad^2/s^2] (0 beyond N_b)
    residual: np.ndarray        # (6,) free-beam static point flexibility left out of each beam [m/N | rad/(N m)]
    res_bay: np.ndarray         # (3, N_XI+1, 2, Ns): wheel-pad coupling table H_r(xi) of the left-out modes, real and imaginary parts (residual.py)
    res_pad: np.ndarray         # (3, Ns): compliance A_r in series with the pads, per DFT residue (residual.py)
    bay_roots: np.ndarray       # (Ns, 2, Ns): [p, 0 / 1, r] = cos, sin(2 pi r p / Ns), the rotation of bay p's couplings
    fnd_offset: int             # start of the foundation DOFs in q
    inv_mass: np.ndarray        # (n_dof,) inverse mass (1 for rail modes) [1/kg, 1/(kg m^2)]
    y_seat: np.ndarray          # (2,) lateral rail seat positions [m], left negative
    h_head: float               # shear centre to top of head [m]
    h_foot: float               # shear centre to bottom of foot [m]
    kpv: float                  # pad vertical stiffness / damping
    cpv: float
    kpt: float                  # pad roll stiffness / damping (kpv b_f^2 / 12) [N m/rad]
    cpt: float
    kpl: float                  # pad lateral stiffness / damping
    cpl: float
    kbv: float                  # sleeper-ballast vertical
    cbv: float
    kfv: float                  # ballast-subgrade
    cfv: float
    kw: float                   # ballast shear, longitudinal neighbours
    cw: float
    kx: float                   # ballast shear, left-right
    cx: float
    ksl: float                  # sleeper-ballast lateral
    csl: float
    el_stiffness: np.ndarray    # (n_el,) element table of one sleeper bay (foundation.CellElements)
    el_damping: np.ndarray      # (n_el,)
    el_seat: np.ndarray         # (n_el, 6)
    el_cell: np.ndarray         # (n_el, 5)
    el_next: np.ndarray         # (n_el, 5)
    cell_mass: np.ndarray       # (5,) [kg, kg, kg m^2, kg, kg]
    omega_max: float            # highest natural circular frequency of the undamped track [rad/s]
    zeta_top: float             # damping ratio of that mode (Rayleigh quotient)
    fft_axes: np.ndarray        # (1,) uint64 [0]: the axis argument of the FFT (flexrail.track.fft)
    fold_pos: np.ndarray        # (n_max+1,) int64, n mod Ns
    fold_neg: np.ndarray        # (n_max+1,) int64, -n mod Ns


class TrackWork(NamedTuple):
    """Scratch arrays of the track kernels for one run (the Data side of the Model/Data split)."""

    seat: np.ndarray   # (6, Ns) complex128: rail at the seats, displacement + i velocity
    force: np.ndarray  # (6, Ns) float64: pad element forces, index 3 j + (vertical, lateral, roll) [N, N, N m]
    spec: np.ndarray   # (3, Ns) complex128: packed transforms (two real arrays per complex FFT)
    trig: np.ndarray   # (N_SLOT, 2, n_max+1) float64: cos, sin(k_n x) at the slots' positions
    pad: np.ndarray    # (6, Ns) complex128: DFT of the pad element forces (state: relaxed in series, residual.py)
    rail: np.ndarray   # (6, 2, Ns): DFT of the pad forces on each rail beam, real and imaginary parts
    wres: np.ndarray   # (6, 2, Ns): left-out deflection at the seats from the wheel loads, this step (one-sided spectrum, re / im)
    wrate: np.ndarray  # (6, 2, Ns): its rate (the wheels' motion and their loads' change)
    wload: np.ndarray  # (N_LOAD_HISTORY, N_WHEEL, 3): wheel loads fz, fy, mx + h_head fy of the last steps, newest first (state)
    u: np.ndarray      # (N_SLOT, 3, 2, Ns): wheel-pad couplings at the last N_SLOT positions (re / im)
    du: np.ndarray     # (N_SLOT, 3, 2, Ns): their mean slope along x over the step [1/m] (residual.wheel_slope)
    slot_x: np.ndarray  # (N_SLOT,) the positions they are for (NaN: empty)
    du_half: np.ndarray  # (N_SLOT,) the half window du is for [m] (speed dt / 2; NaN: none yet for the slot's position)
    slot_next: np.ndarray  # (1,) int64: the slot to overwrite next
    pad_coef: np.ndarray  # (Ns, 10) the pads' series coefficients for the step pad_dt (kernels._pad_coefficients)
    pad_dt: np.ndarray    # (1,) the step they are for (NaN: none)


def new_track_work(model: "TrackModel") -> TrackWork:
    """Fresh scratch for the kernels of ``model``."""
    ns = model.n_sleepers
    c = np.complex128
    return TrackWork(np.zeros((N_BEAM, ns), dtype=c), np.zeros((N_BEAM, ns)), np.zeros((3, ns), dtype=c),
                     np.zeros((N_SLOT, 2, model.n_max + 1)), np.zeros((N_BEAM, ns), dtype=c), np.zeros((N_BEAM, 2, ns)),
                     np.zeros((N_BEAM, 2, ns)), np.zeros((N_BEAM, 2, ns)),
                     np.zeros((N_LOAD_HISTORY, N_WHEEL, 3)), np.zeros((N_SLOT, 3, 2, ns)),
                     np.zeros((N_SLOT, 3, 2, ns)), np.full(N_SLOT, np.nan), np.full(N_SLOT, np.nan),
                     np.zeros(1, dtype=np.int64),
                     np.zeros((ns, 10)), np.full(1, np.nan))


def _split(a: np.ndarray, axis: int) -> np.ndarray:
    """The real and imaginary parts of ``a`` as a new axis ``axis`` (contiguous): the kernels' layout, whose
    loops over the residues vectorise (a complex array's do not)."""
    return np.ascontiguousarray(np.stack([a.real, a.imag], axis=axis))


def ring_sleepers(track: TrackSpec) -> int:
    """Number of sleepers of the ring: the least Ns with Ns Ls >= window_length (>= 8)."""
    need = math.ceil(track.window_length / track.sleeper.spacing - 1e-9)
    return max(8, need)


def beam_families(track: TrackSpec, ring_length: float) -> tuple[BeamFamily, BeamFamily, BeamFamily]:
    """Vertical, lateral and torsion modal data of one rail (both rails are the same)."""
    r = track.rail
    rho = r.mass_per_length / r.area
    omega_cut = 2.0 * math.pi * track.cutoff_frequency
    omega_cut_lat = 2.0 * math.pi * track.cutoff_frequency_lateral
    timo = r.beam_model == "timoshenko"
    vert = bending_family(ring_length, omega_cut, r.young_modulus * r.inertia_vertical,
                          r.shear_coefficient * r.shear_modulus * r.area, r.mass_per_length,
                          rho * r.inertia_vertical, timo)
    lat = bending_family(ring_length, omega_cut_lat, r.young_modulus * r.inertia_lateral,
                         r.shear_coefficient_lateral * r.shear_modulus * r.area, r.mass_per_length,
                         rho * r.inertia_lateral, timo)
    tors = torsion_family(ring_length, omega_cut_lat, r.torsion_stiffness, rho * r.polar_inertia)
    return vert, lat, tors


def build_track(track: TrackSpec) -> TrackModel:
    """Build the cyclic track model of ``track`` (a :class:`~flexrail.config.track.TrackSpec`).

    Besides the modal data this computes the highest natural frequency (``omega_max``).
    """
    from flexrail.track.stability import highest_mode  # late import: it builds on the model

    model = _assemble(track)
    omega_max, zeta = highest_mode(model)
    return model._replace(omega_max=omega_max, zeta_top=zeta)


def _assemble(track: TrackSpec) -> TrackModel:
    """The model's arrays, without the eigen-analysis and the residual table."""
    ns = ring_sleepers(track)
    ls = track.sleeper.spacing
    ring = ns * ls
    fams = beam_families(track, ring)
    beams = [fams[f] for _ in range(2) for f in range(3)]
    n_max = max(b.n_max for b in beams)
    beam_n = np.array([b.n_max for b in beams], dtype=np.int64)
    beam_offset = np.zeros(N_BEAM, dtype=np.int64)
    for b in range(1, N_BEAM):
        beam_offset[b] = beam_offset[b - 1] + 2 * beam_n[b - 1] + 1
    fnd = int(beam_offset[-1] + 2 * beam_n[-1] + 1)
    n_dof = fnd + N_CELL * ns
    shape, omega2 = np.zeros((N_BEAM, n_max + 1)), np.zeros((N_BEAM, n_max + 1))
    for b, fam in enumerate(beams):
        shape[b, : fam.n_max + 1] = fam.shape
        omega2[b, : fam.n_max + 1] = fam.omega**2
    el = cell_elements(track)
    c = residual_coefficients(track, ring, fams)
    res_bay, res_pad = residual_tables(c, np.array([b.residual for b in fams]), ns)
    if track.left_out_modes == "point":  # only the wheel's own point residual (kept in model.residual)
        res_bay, res_pad = np.zeros_like(res_bay), np.zeros_like(res_pad)
    roots = np.exp(2j * np.pi * np.arange(ns) / ns)
    inv_mass = np.ones(n_dof)
    for c in range(N_CELL):
        inv_mass[fnd + c * ns: fnd + (c + 1) * ns] = 1.0 / el.cell_mass[c]
    pad, bal, sl = track.pad, track.ballast, track.sleeper
    e2 = pad_roll_stiffness_factor(track)
    model = TrackModel(
        n_dof=n_dof, n_sleepers=ns, spacing=ls, ring_length=ring, n_max=n_max, beam_offset=beam_offset,
        beam_n=beam_n, wave_step=2.0 * math.pi / ring, shape=shape, omega2=omega2,
        residual=np.array([b.residual for b in beams]), res_bay=_split(res_bay, 2), res_pad=res_pad,
        bay_roots=_split(roots[np.outer(np.arange(ns), np.arange(ns)) % ns], 1), fnd_offset=fnd, inv_mass=inv_mass,
        y_seat=rail_seat_offsets(track), h_head=head_above_shear_centre(track),
        h_foot=foot_below_shear_centre(track),
        kpv=pad.kv, cpv=pad.cv, kpt=pad.kv * e2, cpt=pad.cv * e2, kpl=pad.kl, cpl=pad.cl,
        kbv=bal.kv, cbv=bal.cv, kfv=bal.subgrade_stiffness, cfv=bal.subgrade_damping,
        kw=bal.shear_stiffness, cw=bal.shear_damping, kx=bal.cross_shear_stiffness, cx=bal.cross_shear_damping,
        ksl=sl.lateral_stiffness, csl=sl.lateral_damping,
        el_stiffness=el.stiffness, el_damping=el.damping, el_seat=el.seat, el_cell=el.cell, el_next=el.next_cell,
        cell_mass=el.cell_mass, omega_max=0.0, zeta_top=0.0,
        fft_axes=fft_axes(),
        fold_pos=np.arange(n_max + 1, dtype=np.int64) % ns, fold_neg=(-np.arange(n_max + 1, dtype=np.int64)) % ns,
    )
    return model
