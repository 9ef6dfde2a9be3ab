"""Compiled (Numba) kernels of the track: accelerations and rail kinematics at the wheels.

The kernels allocate nothing; they write only into the caller's :class:`~flexrail.track.model.TrackWork`
(scratch and the pads' and wheel loads' state) and outputs, so one model serves any number of
concurrent runs. A step calls :func:`track_pads`, then :func:`rail_kinematics`, then (after the
contact) :func:`track_rails`; :func:`track_accelerations` is a static evaluation of all three.

Forces and kinematics at a wheel contact point (rail ``j``, position ``x`` along the track, wrapped
onto the ring): ``fz`` acts downward (+Z) on the top of the head, ``fy`` to the right (+Y) on the top
of the head, ``mx`` is the moment about X of the contact forces about the rail's head reference
point (top of the head on the rail's centre line), right-handed about X. On the rail's beams these
give the vertical bending load ``fz``, the lateral bending load ``fy`` and the torque about the shear
centre ``mx + h_head * fy``.

Cost per step: one complex FFT of length Ns per beam for the seat kinematics (6), three forward and
three inverse for the pad forces in series (two real rows packed per complex transform), O(N_b)
per beam for the (un)folding of the spectra, O(Ns) for the foundation and the per-residue solve,
and per wheelset position O(n_max + 3 Ns) for the mode shapes and the couplings with the pads.
"""

from __future__ import annotations

import math

from numba import njit

from flexrail._jit import NO_NRT
from flexrail.track.fft import fft_inplace
from flexrail.track.residual import FAST, wheel_slope, wheel_weights

# the wheel loads at this step, before the contact has given them, from the last three steps
# P0, P1, P2 (newest first): P = A0 P0 + A1 P1 + A2 P2 and dP/dt = (B0 P0 + B1 P1 + B2 P2) / dt,
# the quadratic through them, extrapolated (its value and its slope at this step)
EXTRAP_A = (3.0, -3.0, 1.0)
EXTRAP_B = (2.5, -4.0, 1.5)


@njit(**NO_NRT, cache=True, nogil=True, fastmath=FAST)
def _seat_kinematics(m, tw, q, qd):
    """Rail quantities at every rail seat: ``tw.seat[b, i] = w_b(x_i) + 1j * w_b_dot(x_i)``: the
    modes plus the left-out modes' deflection under the wheel loads (``tw.wres``) and its rate
    (``tw.wrate``, :func:`wheel_field`)."""
    ns = m.n_sleepers
    for b in range(6):
        p = tw.seat[b]
        for i in range(ns):
            p[i] = 0.0
        o = m.beam_offset[b]
        s = m.shape[b]
        p[0] += s[0] * complex(q[o], qd[o])
        nb = m.beam_n[b]
        for n in range(1, nb + 1):
            a, bb = q[o + n], q[o + nb + n]
            ad, bd = qd[o + n], qd[o + nb + n]
            h = 0.5 * s[n]
            # Hermitian spectra of displacement (a, b) and velocity (ad, bd), packed as disp + i vel
            p[m.fold_pos[n]] += h * complex(a + bd, ad - bb)
            p[m.fold_neg[n]] += h * complex(a - bd, ad + bb)
        wr, wi = tw.wres[b, 0], tw.wres[b, 1]
        vr, vi = tw.wrate[b, 0], tw.wrate[b, 1]
        for r in range(ns // 2 + 1):
            rn = ns - r if r > 0 else 0
            # Hermitian parts of the one-sided displacement and rate spectra (real fields), packed as
            # displacement + i rate like the modes
            d_re = 0.5 * (wr[r] + wr[rn])
            d_im = 0.5 * (wi[r] - wi[rn])
            v_re = 0.5 * (vr[r] + vr[rn])
            v_im = 0.5 * (vi[r] - vi[rn])
            p[r] += complex(d_re - v_im, d_im + v_re)
            if rn != r:
                p[rn] += complex(d_re + v_im, v_re - d_im)
        fft_inplace(p, m.fft_axes, -1.0)


@njit(**NO_NRT, cache=True, nogil=True)
def _pad_elements(m, tw, q, qd):
    """Pad element forces without the left-out modes' series compliance, into ``tw.force``."""
    ns = m.n_sleepers
    f0 = m.fnd_offset
    seat = tw.seat
    pf = tw.force
    for i in range(ns):
        zs, ys, ps = q[f0 + i], q[f0 + ns + i], q[f0 + 2 * ns + i]
        zsd, ysd, psd = qd[f0 + i], qd[f0 + ns + i], qd[f0 + 2 * ns + i]
        for j in range(2):
            yj = m.y_seat[j]
            wv, wl, th = seat[3 * j, i], seat[3 * j + 1, i], seat[3 * j + 2, i]
            pf[3 * j, i] = m.kpv * (wv.real - zs - yj * ps) + m.cpv * (wv.imag - zsd - yj * psd)
            pf[3 * j + 1, i] = (m.kpl * (wl.real - m.h_foot * th.real - ys)
                                + m.cpl * (wl.imag - m.h_foot * th.imag - ysd))
            pf[3 * j + 2, i] = m.kpt * (th.real - ps) + m.cpt * (th.imag - psd)


@njit(**NO_NRT, cache=True, nogil=True)
def _pad_coefficients(m, tw, dt):
    """Backward-Euler coefficients of the pads in series, per residue, for step ``dt`` (0: static)."""
    inv_h = 1.0 / dt if dt > 0.0 else 0.0
    hf = m.h_foot
    for r in range(m.n_sleepers):
        av, al, at = m.res_pad[0, r], m.res_pad[1, r], m.res_pad[2, r]
        cah = m.cpv * av * inv_h
        tw.pad_coef[r, 0] = 1.0 / (1.0 + m.kpv * av + cah)
        tw.pad_coef[r, 1] = cah
        # 2x2 compliance of (lateral pad force, roll pad moment) through the lateral and torsion beams
        a11, a12, a22 = al + hf * hf * at, -hf * at, at
        k1, k2, c1, c2 = m.kpl, m.kpt, m.cpl * inv_h, m.cpt * inv_h
        m11, m12 = 1.0 + (k1 + c1) * a11, (k1 + c1) * a12
        m21, m22 = (k2 + c2) * a12, 1.0 + (k2 + c2) * a22
        inv_det = 1.0 / (m11 * m22 - m12 * m21)
        tw.pad_coef[r, 2], tw.pad_coef[r, 3] = m22 * inv_det, -m12 * inv_det
        tw.pad_coef[r, 4], tw.pad_coef[r, 5] = -m21 * inv_det, m11 * inv_det
        tw.pad_coef[r, 6], tw.pad_coef[r, 7] = c1 * a11, c1 * a12
        tw.pad_coef[r, 8], tw.pad_coef[r, 9] = c2 * a12, c2 * a22
    tw.pad_dt[0] = dt


@njit(**NO_NRT, cache=True, nogil=True, fastmath=FAST)
def _pads_in_series(m, tw, dt):
    """The pad element forces with the left-out modes in series, residue by residue (backward Euler
    of ``(I + K A) F + C A dF/dt = F0``; dt = 0: the quasi-static limit). Writes the forces' DFT
    (``tw.pad``, the state), the DFT of the forces on the rail beams (``tw.rail``) and the forces
    themselves (``tw.force``)."""
    ns = m.n_sleepers
    g = tw.spec
    hf = m.h_foot
    for kind in range(3):
        gk = g[kind]
        for i in range(ns):
            gk[i] = complex(tw.force[kind, i], tw.force[3 + kind, i])
        fft_inplace(gk, m.fft_axes, 1.0)
    if tw.pad_dt[0] != dt:
        _pad_coefficients(m, tw, dt)
    pc = tw.pad_coef
    pad, rail = tw.pad, tw.rail
    for r in range(ns):
        rn = (ns - r) % ns
        vd, vc = pc[r, 0], pc[r, 1]
        i11, i12, i21, i22 = pc[r, 2], pc[r, 3], pc[r, 4], pc[r, 5]
        c11, c12, c21, c22 = pc[r, 6], pc[r, 7], pc[r, 8], pc[r, 9]
        for j in range(2):
            # unpack the two real transforms of each packed pair: left = (g_r + conj g_-r)/2,
            # right = (g_r - conj g_-r)/(2i); in real arithmetic (every coefficient is real, and a float times
            # a complex is a complex product in Numba)
            if j == 0:
                e0r, e0i = 0.5 * (g[0, r].real + g[0, rn].real), 0.5 * (g[0, r].imag - g[0, rn].imag)
                e1r, e1i = 0.5 * (g[1, r].real + g[1, rn].real), 0.5 * (g[1, r].imag - g[1, rn].imag)
                e2r, e2i = 0.5 * (g[2, r].real + g[2, rn].real), 0.5 * (g[2, r].imag - g[2, rn].imag)
            else:
                e0r, e0i = 0.5 * (g[0, r].imag + g[0, rn].imag), -0.5 * (g[0, r].real - g[0, rn].real)
                e1r, e1i = 0.5 * (g[1, r].imag + g[1, rn].imag), -0.5 * (g[1, r].real - g[1, rn].real)
                e2r, e2i = 0.5 * (g[2, r].imag + g[2, rn].imag), -0.5 * (g[2, r].real - g[2, rn].real)
            b = 3 * j
            pv, pl, pt = pad[b, r], pad[b + 1, r], pad[b + 2, r]
            fvr, fvi = (e0r + vc * pv.real) * vd, (e0i + vc * pv.imag) * vd
            r1r = e1r + c11 * pl.real + c12 * pt.real
            r1i = e1i + c11 * pl.imag + c12 * pt.imag
            r2r = e2r + c21 * pl.real + c22 * pt.real
            r2i = e2i + c21 * pl.imag + c22 * pt.imag
            flr, fli = i11 * r1r + i12 * r2r, i11 * r1i + i12 * r2i
            ftr, fti = i21 * r1r + i22 * r2r, i21 * r1i + i22 * r2i
            pad[b, r], pad[b + 1, r], pad[b + 2, r] = complex(fvr, fvi), complex(flr, fli), complex(ftr, fti)
            rail[b, 0, r], rail[b, 1, r] = -fvr, -fvi
            rail[b + 1, 0, r], rail[b + 1, 1, r] = -flr, -fli
            rail[b + 2, 0, r], rail[b + 2, 1, r] = -ftr + hf * flr, -fti + hf * fli
    inv_n = 1.0 / ns
    for kind in range(3):
        gk = g[kind]
        for r in range(ns):
            gk[r] = tw.pad[kind, r] + 1j * tw.pad[3 + kind, r]
        fft_inplace(gk, m.fft_axes, -1.0)
        for i in range(ns):
            tw.force[kind, i] = gk[i].real * inv_n
            tw.force[3 + kind, i] = gk[i].imag * inv_n


@njit(**NO_NRT, cache=True, nogil=True)
def _foundation(m, tw, q, qd, acc):
    """Foundation accelerations into ``acc`` from the pad element forces ``tw.force``."""
    ns = m.n_sleepers
    f0 = m.fnd_offset
    pf = tw.force
    for i in range(ns):
        inext = (i + 1) % ns
        iprev = (i - 1) % ns
        zs, ys, ps = q[f0 + i], q[f0 + ns + i], q[f0 + 2 * ns + i]
        zsd, ysd, psd = qd[f0 + i], qd[f0 + ns + i], qd[f0 + 2 * ns + i]
        fz_s = 0.0
        fy_s = 0.0
        m_s = 0.0
        fb0 = 0.0
        fb1 = 0.0
        for j in range(2):
            yj = m.y_seat[j]
            zb, zbd = q[f0 + (3 + j) * ns + i], qd[f0 + (3 + j) * ns + i]
            f = pf[3 * j, i]
            fz_s += f
            m_s += f * yj + pf[3 * j + 2, i]
            fy_s += pf[3 * j + 1, i]
            # sleeper on ballast
            f = m.kbv * (zs + yj * ps - zb) + m.cbv * (zsd + yj * psd - zbd)
            fz_s -= f
            m_s -= f * yj
            fbj = f
            # subgrade
            fbj -= m.kfv * zb + m.cfv * zbd
            # shear to both longitudinal neighbours
            zn, znd = q[f0 + (3 + j) * ns + inext], qd[f0 + (3 + j) * ns + inext]
            zp, zpd = q[f0 + (3 + j) * ns + iprev], qd[f0 + (3 + j) * ns + iprev]
            fbj -= m.kw * (2.0 * zb - zn - zp) + m.cw * (2.0 * zbd - znd - zpd)
            if j == 0:
                fb0 = fbj
            else:
                fb1 = fbj
        # left-right ballast shear
        d = q[f0 + 3 * ns + i] - q[f0 + 4 * ns + i]
        dd = qd[f0 + 3 * ns + i] - qd[f0 + 4 * ns + i]
        f = m.kx * d + m.cx * dd
        fb0 -= f
        fb1 += f
        fy_s -= m.ksl * ys + m.csl * ysd
        acc[f0 + i] = fz_s * m.inv_mass[f0 + i]
        acc[f0 + ns + i] = fy_s * m.inv_mass[f0 + ns + i]
        acc[f0 + 2 * ns + i] = m_s * m.inv_mass[f0 + 2 * ns + i]
        acc[f0 + 3 * ns + i] = fb0 * m.inv_mass[f0 + 3 * ns + i]
        acc[f0 + 4 * ns + i] = fb1 * m.inv_mass[f0 + 4 * ns + i]


@njit(**NO_NRT, cache=True, nogil=True, fastmath=FAST)
def _rail_modal_accelerations(m, tw, q, acc):
    """Free-beam stiffness and the projection of the pad forces (``tw.rail``) onto the rail modes."""
    for b in range(6):
        gr, gi = tw.rail[b, 0], tw.rail[b, 1]
        o = m.beam_offset[b]
        s = m.shape[b]
        w2 = m.omega2[b]
        nb = m.beam_n[b]
        acc[o] = s[0] * gr[0] - w2[0] * q[o]
        for n in range(1, nb + 1):
            r = m.fold_pos[n]
            acc[o + n] = s[n] * gr[r] - w2[n] * q[o + n]
            acc[o + nb + n] = -s[n] * gi[r] - w2[n] * q[o + nb + n]


@njit(**NO_NRT, cache=True, nogil=True, inline="always")
def _wheel_trig(wave_step, c, s, x):
    """``c[n] = cos(k_n x)``, ``s[n] = sin(k_n x)``, n = 0..n_max (the arrays' length), k_n = n wave_step.

    Eight seeds by angle addition, then ``e^{i(n+8)kx} = e^{inkx} e^{i8kx}`` in eight independent
    chains (vectorisable; round-off grows like n/8 ulp).
    """
    kx = wave_step * x
    c1, s1 = math.cos(kx), math.sin(kx)
    c8, s8 = math.cos(8.0 * kx), math.sin(8.0 * kx)
    top = c.size
    c[0], s[0] = 1.0, 0.0
    for n in range(1, min(8, top)):
        c[n] = c[n - 1] * c1 - s[n - 1] * s1
        s[n] = s[n - 1] * c1 + c[n - 1] * s1
    for n in range(8, top):
        c[n] = c[n - 8] * c8 - s[n - 8] * s8
        s[n] = s[n - 8] * c8 + c[n - 8] * s8


@njit(**NO_NRT, cache=True, nogil=True, fastmath=True)
def _add_point_loads(m, tw, b, k0, k1, k2, k3, f0, f1, f2, f3, acc):
    """Generalised forces of up to four point loads ``f0..f3`` on beam ``b`` at the positions of the slots
    ``k0..k3`` (their cos, sin tables), in one pass over the modes (a load of 0 adds nothing: fewer
    loads pass 0 with any slot). One pass instead of one per load: the modes' accelerations are read
    and written once (3.4 -> 1.4 us for the 24 loads of a step, in isolation)."""
    o = m.beam_offset[b]
    nb = m.beam_n[b]
    s = m.shape[b]
    c0, c1, c2, c3 = tw.trig[k0, 0], tw.trig[k1, 0], tw.trig[k2, 0], tw.trig[k3, 0]
    s0, s1, s2, s3 = tw.trig[k0, 1], tw.trig[k1, 1], tw.trig[k2, 1], tw.trig[k3, 1]
    for n in range(nb + 1):
        acc[o + n] += s[n] * (c0[n] * f0 + c1[n] * f1 + c2[n] * f2 + c3[n] * f3)
    for n in range(1, nb + 1):
        acc[o + nb + n] += s[n] * (s0[n] * f0 + s1[n] * f1 + s2[n] * f2 + s3[n] * f3)


@njit(**NO_NRT, cache=True, nogil=True, inline="always")
def _add_rail_loads(m, tw, j, k0, k1, k2, k3, z0, z1, z2, z3, y0, y1, y2, y3, t0, t1, t2, t3, acc):
    """Up to four wheels' loads on rail ``j`` (vertical ``z``, lateral ``y``, torque about the shear centre
    ``t``) at the positions of the slots ``k0..k3``: one pass per beam (:func:`_add_point_loads`)."""
    _add_point_loads(m, tw, 3 * j, k0, k1, k2, k3, z0, z1, z2, z3, acc)
    _add_point_loads(m, tw, 3 * j + 1, k0, k1, k2, k3, y0, y1, y2, y3, acc)
    _add_point_loads(m, tw, 3 * j + 2, k0, k1, k2, k3, t0, t1, t2, t3, acc)


@njit(**NO_NRT, cache=True, nogil=True, fastmath=FAST)
def _point_values(m, c, sn, b, q, qd):
    """(value, rate) of beam ``b`` at the point of ``c, sn`` (cos, sin): its deflection (or twist) for
    coordinates ``q`` and for ``qd``. Four partial sums each, added in a fixed order (the dot products
    are latency-bound with one; the result does not depend on the arrays' alignment)."""
    o = m.beam_offset[b]
    nb = m.beam_n[b]
    s = m.shape[b]
    v0 = s[0] * q[o]
    r0 = s[0] * qd[o]
    v1 = v2 = v3 = 0.0
    r1 = r2 = r3 = 0.0
    n = 1
    while n + 3 <= nb:
        w0, w1, w2, w3 = s[n] * c[n], s[n + 1] * c[n + 1], s[n + 2] * c[n + 2], s[n + 3] * c[n + 3]
        z0, z1, z2, z3 = s[n] * sn[n], s[n + 1] * sn[n + 1], s[n + 2] * sn[n + 2], s[n + 3] * sn[n + 3]
        i, k = o + n, o + nb + n
        v0 += w0 * q[i] + z0 * q[k]
        v1 += w1 * q[i + 1] + z1 * q[k + 1]
        v2 += w2 * q[i + 2] + z2 * q[k + 2]
        v3 += w3 * q[i + 3] + z3 * q[k + 3]
        r0 += w0 * qd[i] + z0 * qd[k]
        r1 += w1 * qd[i + 1] + z1 * qd[k + 1]
        r2 += w2 * qd[i + 2] + z2 * qd[k + 2]
        r3 += w3 * qd[i + 3] + z3 * qd[k + 3]
        n += 4
    while n <= nb:
        w0, z0 = s[n] * c[n], s[n] * sn[n]
        v0 += w0 * q[o + n] + z0 * q[o + nb + n]
        r0 += w0 * qd[o + n] + z0 * qd[o + nb + n]
        n += 1
    return (v0 + v1) + (v2 + v3), (r0 + r1) + (r2 + r3)


@njit(**NO_NRT, cache=True, nogil=True, fastmath=FAST)
def _residue_value(g, u):
    """``Re sum_r g_r u_r`` (the pads' left-out field at a wheel), with four partial sums; ``g``, ``u``
    (2, Ns): real and imaginary parts."""
    ns = g.shape[1]
    gr, gi, ur, ui = g[0], g[1], u[0], u[1]
    a0 = a1 = a2 = a3 = 0.0
    r = 0
    while r + 3 < ns:
        a0 += gr[r] * ur[r] - gi[r] * ui[r]
        a1 += gr[r + 1] * ur[r + 1] - gi[r + 1] * ui[r + 1]
        a2 += gr[r + 2] * ur[r + 2] - gi[r + 2] * ui[r + 2]
        a3 += gr[r + 3] * ur[r + 3] - gi[r + 3] * ui[r + 3]
        r += 4
    while r < ns:
        a0 += gr[r] * ur[r] - gi[r] * ui[r]
        r += 1
    return (a0 + a1) + (a2 + a3)


@njit(**NO_NRT, cache=True, nogil=True, inline="always")
def wrap(m, x):
    """Position on the ring, in [0, L)."""
    r = x % m.ring_length
    return r if r >= 0.0 else r + m.ring_length


@njit(**NO_NRT, cache=True, nogil=True)
def track_pads(m, tw, q, qd, wheel_x, wheel_rail, speed, dt, acc_out):
    """First half of the track's accelerations: rail seat kinematics, pad forces (with the
    left-out modes in series) and the foundation's accelerations into ``acc_out``.

    Call before :func:`rail_kinematics` (which reads the pad forces) and :func:`track_rails` for the
    same state. ``wheel_x``, ``wheel_rail``: the wheels' positions now and rails; ``speed`` their speed
    along x [m/s]; dt is the step since the last call (the pads' series relaxation, the wheel loads'
    extrapolation); dt = 0 is a static evaluation: a pure function of ``q, qd``, the wheel positions
    and the wheel loads last set (:func:`set_wheel_loads`).
    """
    wheel_field(m, tw, wheel_x, wheel_rail, speed, dt)
    _seat_kinematics(m, tw, q, qd)
    _pad_elements(m, tw, q, qd)
    _pads_in_series(m, tw, dt)
    _foundation(m, tw, q, qd, acc_out)


@njit(**NO_NRT, cache=True, nogil=True)
def _held_slot(slot_x, x):
    """Index of the slot holding position ``x`` (``slot_x``: the slots' positions), or -1."""
    for k in range(slot_x.size):
        if slot_x[k] == x:
            return k
    return -1


@njit(**NO_NRT, cache=True, nogil=True)
def _slot(m, tw, x):
    """Index of the slot holding the wheel-pad couplings at position ``x`` (computed if not held, in the
    slot used longest ago): both wheels of a wheelset, and the kinematics and loads of one step, share them.
    (Called per wheel and step: cheap because the kernels count no references, flexrail._jit.)"""
    k = _held_slot(tw.slot_x, x)
    if k >= 0:
        return k
    k = tw.slot_next[0]
    tw.slot_next[0] = (k + 1) % tw.slot_x.size
    wheel_weights(m, x, tw.u[k])
    tw.du_half[k] = math.nan  # the slope of the new position is computed when a step needs it (wheel_field)
    _wheel_trig(m.wave_step, tw.trig[k, 0], tw.trig[k, 1], x)
    tw.slot_x[k] = x
    return k


@njit(**NO_NRT, cache=True, nogil=True)
def set_wheel_loads(m, tw, fz, fy, mx, dt):
    """Record the wheel loads of this step (``tw.wload``) for the left-out field at the pads of the
    next steps (:func:`wheel_field`). ``dt`` > 0 (a step): they become the newest of the last three;
    dt = 0 (a static evaluation, or the start of a run): all three. (A float, not a bool flag: Numba
    compiles a function once per literal bool it is called with.)"""
    if fz.size > tw.wload.shape[1]:
        raise ValueError("set_wheel_loads: more wheels than the track work keeps (flexrail.track.model.N_WHEEL)")
    h = m.h_head
    levels = tw.wload.shape[0]
    for w in range(fz.size):
        for f in range(3):
            load = fz[w] if f == 0 else (fy[w] if f == 1 else mx[w] + h * fy[w])
            if dt > 0.0:
                for lv in range(levels - 1, 0, -1):
                    tw.wload[lv, w, f] = tw.wload[lv - 1, w, f]
                tw.wload[0, w, f] = load
            else:
                for lv in range(levels):
                    tw.wload[lv, w, f] = load


@njit(**NO_NRT, cache=True, nogil=True, fastmath=FAST)
def wheel_field(m, tw, wheel_x, wheel_rail, speed, dt):
    """The left-out modes' deflection at the rail seats under the wheel loads at this step
    (``tw.wres``) and its rate (``tw.wrate``), for :func:`track_pads`.

    The wheels are where they are now (``wheel_x``): the couplings ``u_r(x)`` and their slope along x
    are exact functions of the position, so the kink of the field when a wheel passes over a pad falls
    where it is, and its slope is the mean over the step (:func:`~flexrail.track.residual.wheel_slope`),
    so a kink inside a step counts in proportion. The loads are not known yet (the contact comes after
    the pads); they are extrapolated from the last three steps (``EXTRAP_A``, ``EXTRAP_B``). The rate is
    ``speed du/dx P + u dP/dt``.
    dt = 0 (a static evaluation): the last loads as they are, without rate.
    """
    ns = m.n_sleepers
    a0, a1, a2 = EXTRAP_A
    inv = 1.0 / dt if dt > 0.0 else 0.0
    b0, b1, b2 = EXTRAP_B[0] * inv, EXTRAP_B[1] * inv, EXTRAP_B[2] * inv
    vel = speed if dt > 0.0 else 0.0
    half = 0.5 * vel * dt  # the window of the couplings' mean slope: the step's travel
    wl = tw.wload
    nw = wheel_x.size
    if nw > wl.shape[1]:
        raise ValueError("wheel_field: more wheels than the track work keeps (flexrail.track.model.N_WHEEL)")
    wres, wrate = tw.wres, tw.wrate
    for b in range(6):
        for c in range(2):
            for r in range(ns):
                wres[b, c, r] = 0.0
                wrate[b, c, r] = 0.0
    for w in range(nw):
        b = 3 * wheel_rail[w]
        x = wrap(m, wheel_x[w])
        k = _slot(m, tw, x)
        if tw.du_half[k] != half:  # both wheels of a wheelset share it
            wheel_slope(m, x, half, tw.du[k])
            tw.du_half[k] = half
        u, du = tw.u[k], tw.du[k]
        for f in range(3):
            load = a0 * wl[0, w, f] + a1 * wl[1, w, f] + a2 * wl[2, w, f]
            rate = b0 * wl[0, w, f] + b1 * wl[1, w, f] + b2 * wl[2, w, f]
            kin = vel * load
            ur, ui, dr, di = u[f, 0], u[f, 1], du[f, 0], du[f, 1]
            wr, wi = wres[b + f, 0], wres[b + f, 1]
            vr, vi = wrate[b + f, 0], wrate[b + f, 1]
            for r in range(ns):
                # conj(u) load and conj(u) rate + conj(du) v load, part by part (the rows vectorise)
                wr[r] += ur[r] * load
                wi[r] += -ui[r] * load
                vr[r] += ur[r] * rate + dr[r] * kin
                vi[r] += -(ui[r] * rate + di[r] * kin)


@njit(**NO_NRT, cache=True, nogil=True)
def track_rails(m, tw, q, wheel_x, wheel_rail, fz, fy, mx, dt, acc_out):
    """Second half: the rail modes' accelerations under the pad forces and the wheel loads (fz
    downward, fy to the right, both at the top of the head, mx about X at the head reference point;
    rail modal mass 1, so ``acc`` of a mode is its generalised force minus ``omega_n^2 q``). With
    dt > 0 the loads are also recorded for the next steps' field at the pads (:func:`set_wheel_loads`)."""
    _rail_modal_accelerations(m, tw, q, acc_out)
    nw = wheel_x.size
    for j in range(2):  # each rail's wheels, up to four per pass, in their order
        ks0 = ks1 = ks2 = ks3 = 0
        z0 = z1 = z2 = z3 = y0 = y1 = y2 = y3 = t0 = t1 = t2 = t3 = 0.0
        got = 0
        for w in range(nw):
            if wheel_rail[w] != j:
                continue
            x = wrap(m, wheel_x[w])
            k = _held_slot(tw.slot_x, x)
            # a pass holds only positions that stay in their slots: a position not held (a static evaluation
            # with more positions than slots) would take a slot that the pass may still read, so the pass
            # goes first
            if got == 4 or (got > 0 and k < 0):
                _add_rail_loads(m, tw, j, ks0, ks1, ks2, ks3, z0, z1, z2, z3, y0, y1, y2, y3, t0, t1, t2, t3,
                                acc_out)
                ks0 = ks1 = ks2 = ks3 = 0
                z0 = z1 = z2 = z3 = y0 = y1 = y2 = y3 = t0 = t1 = t2 = t3 = 0.0
                got = 0
            if k < 0:
                k = _slot(m, tw, x)
            z, y, t = fz[w], fy[w], mx[w] + m.h_head * fy[w]
            if got == 0:
                ks0, z0, y0, t0 = k, z, y, t
            elif got == 1:
                ks1, z1, y1, t1 = k, z, y, t
            elif got == 2:
                ks2, z2, y2, t2 = k, z, y, t
            else:
                ks3, z3, y3, t3 = k, z, y, t
            got += 1
        if got > 0:
            _add_rail_loads(m, tw, j, ks0, ks1, ks2, ks3, z0, z1, z2, z3, y0, y1, y2, y3, t0, t1, t2, t3, acc_out)
    if dt > 0.0:
        set_wheel_loads(m, tw, fz, fy, mx, dt)


@njit(**NO_NRT, cache=True, nogil=True)
def track_accelerations(m, tw, q, qd, wheel_x, wheel_rail, fz, fy, mx, acc_out):
    """Static-evaluation accelerations ``acc_out`` (n_dof) of the track under wheel loads at fixed
    positions: :func:`set_wheel_loads`, :func:`track_pads` and :func:`track_rails` with dt = 0.

    wheel_x (nw,) absolute positions [m] (wrapped here), wheel_rail (nw,) int 0 left / 1 right,
    fz (nw,) [N] downward, fy (nw,) [N] to the right, mx (nw,) [N m] (see :func:`track_rails`).
    The pads' series compliance is taken quasi-statically (its relaxation time, about 4e-5 s, is
    below any step the explicit scheme takes; the time loop integrates it).
    """
    set_wheel_loads(m, tw, fz, fy, mx, 0.0)
    track_pads(m, tw, q, qd, wheel_x, wheel_rail, 0.0, 0.0, acc_out)
    track_rails(m, tw, q, wheel_x, wheel_rail, fz, fy, mx, 0.0, acc_out)


@njit(**NO_NRT, cache=True, nogil=True, fastmath=FAST)
def rail_kinematics(m, tw, q, qd, wheel_x, wheel_rail, out):
    """Rail motion at the contact points: ``out[w] = [z, z_dot, y, y_dot, roll, roll_dot]``.

    z: vertical deflection of the rail (down +) [m]; y: lateral displacement of the top of the head
    (right +) = shear-centre displacement + h_head * roll [m]; roll right-handed about X [rad].
    The modes plus the left-out modes' deflection under the pad forces of :func:`track_pads` (call
    it first for this state); not included: the deflection under the wheel's own load
    (:func:`~flexrail.track.residual.residual_flexibility`, solved in series with the contact) and
    under the other wheels (a constant of the vehicle), and the rate of the left-out deflection.
    """
    rail = tw.rail
    hh = m.h_head
    for w in range(wheel_x.size):
        k = _slot(m, tw, wrap(m, wheel_x[w]))
        c, sn = tw.trig[k, 0], tw.trig[k, 1]
        j = wheel_rail[w]
        zr, zrd = _point_values(m, c, sn, 3 * j, q, qd)
        yr, yrd = _point_values(m, c, sn, 3 * j + 1, q, qd)
        th, thd = _point_values(m, c, sn, 3 * j + 2, q, qd)
        u = tw.u[k]
        th += _residue_value(rail[3 * j + 2], u[2])
        out[w, 0] = zr + _residue_value(rail[3 * j], u[0])
        out[w, 1] = zrd
        out[w, 2] = yr + _residue_value(rail[3 * j + 1], u[1]) + hh * th
        out[w, 3] = yrd + hh * thd
        out[w, 4] = th
        out[w, 5] = thd
