"""Design experiment for issue 12 (not part of flexrail; NumPy, slow): can the track take a longer step if it is
advanced exactly? Reported, never asserted; numbers in docs/validation/performance.md (session 6).

    python benches/bench_exact_step.py [--substeps N] [--wheel-hold] DT [DT ...]
    python benches/bench_exact_step.py --cost     # the exact step's arithmetic per step, compiled

The track bench of benches/bench_track.py (8 wheels, 925 kg, 65 kN, Hertz linearised at
65 kN, the left-out modes: the vertical pads in series with A_r, the wheel loads' field at the pads, the pads'
field at the wheels, R(0) in series with the contact, wheel on wheel) with the linear track advanced exactly
per Bloch group (exp(A h), first-order hold of the inputs: the forces on the rail members and the wheel
loads' left-out field at the pads) and the contact solved implicitly each step (8 x 8), the wheels by the
average-acceleration rule. Lines fs, 2fs: bench_track._amplitude, mean over the 8 wheels, from 0.2 s of 0.6 s."""
import argparse
import sys
import time
from pathlib import Path

import numpy as np
import scipy.linalg
sys.path.insert(0, str(Path(__file__).resolve().parent))
import bench_track as BT  # noqa: E402
from flexrail.config import load_config
from flexrail.track import build_track
from flexrail.track.bloch import bloch_system
from flexrail.track.foundation import cell_elements
from flexrail.track.residual import couplings

spec = load_config(preset="zhong2014").track
model = build_track(spec)
S = bloch_system(model)
ns, m = S.g.shape
names = cell_elements(spec).names
pads = [i for i, nm in enumerate(names) if nm.startswith("pad_vertical")]  # left rail, right rail
kp, cp = model.el_stiffness[pads], model.el_damping[pads]
a_res = model.res_pad[0].real.copy()  # (Ns,) vertical
mass = np.where(S.real, S.mass, 1.0)
minv = 1.0 / mass
n_rail = m - 5
t = np.zeros((ns, model.el_stiffness.size, m), dtype=complex)
phase = np.exp(2j * np.pi * np.arange(ns) / ns)
for r in range(ns):
    cols = S.beam[r, :n_rail] >= 0
    t[r, :, :n_rail][:, cols] = model.el_seat[:, S.beam[r, :n_rail][cols]] * S.g[r, :n_rail][cols]
    t[r, :, n_rail:] = model.el_cell + model.el_next * phase[r]
Tp = t[:, pads, :]  # (Ns, 2, m)
TpH = np.conj(np.transpose(Tp, (0, 2, 1)))
Kp = S.stiffness - ns * TpH @ (kp[None, :, None] * Tp)
Cp = S.damping - ns * TpH @ (cp[None, :, None] * Tp)
v = BT.SPEED
P0 = BT.LOAD
mw = BT.WHEEL_MASS
kh = 1.5 * P0 ** (1 / 3) / BT.G_HERTZ
wx0, wr = BT.car()
nw = wx0.size
R0 = model.residual[0]
WF = BT.wheel_flex(model, wx0, wr)
L = model.ring_length


def U_of(x):
    """U_r(x) (Ns,) of the vertical family: (u_r + conj(u_-r)) / 2 from the kernel's table."""
    u = couplings(model, x % L)[0]
    return 0.5 * (u + np.conj(u[(-np.arange(ns)) % ns]))


def fvec(x, b, sign):
    return np.where(S.beam == b, S.g * np.exp(sign * 1j * S.k * x), 0.0)


def inputs(x, P):
    """(f (Ns, m), D (Ns, 2)) for wheel loads P at positions x."""
    f = np.zeros((ns, m), complex)
    D = np.zeros((ns, 2), complex)
    for w in range(nw):
        f += P[w] * fvec(x[w] % L, 3 * wr[w], -1)
        D[:, wr[w]] += P[w] * np.conj(U_of(x[w]))
    return f, D


def unit_inputs(x):
    out = []
    for w in range(nw):
        D = np.zeros((ns, 2), complex)
        D[:, wr[w]] = np.conj(U_of(x[w]))
        out.append(np.concatenate([fvec(x[w] % L, 3 * wr[w], -1), D], axis=1))
    return out  # per wheel (Ns, m + 2)


def outputs(x):
    """per wheel: (weights on q (Ns, m), weights on F (Ns, 2)): kept deflection + pads' left-out field."""
    out = []
    for w in range(nw):
        oq = fvec(x[w] % L, 3 * wr[w], +1)
        oF = np.zeros((ns, 2), complex)
        oF[:, wr[w]] = -ns * U_of(x[w])
        out.append((oq, oF))
    return out


def system():
    n = 2 * m + 2
    A = np.zeros((ns, n, n), complex)
    B = np.zeros((ns, n, m + 2), complex)
    for r in range(ns):
        a = a_res[r]
        A[r, :m, m:2 * m] = np.eye(m)
        # F = (Y + cp D) / (cp a): the rail sees -Ns Tp^H F
        A[r, m:2 * m, :m] = -minv[r][:, None] * Kp[r]
        A[r, m:2 * m, m:2 * m] = -minv[r][:, None] * Cp[r]
        A[r, m:2 * m, 2 * m:] = -minv[r][:, None] * (ns * TpH[r] / (cp * a)[None, :])
        B[r, m:2 * m, :m] = np.diag(minv[r])
        B[r, m:2 * m, m:] = -minv[r][:, None] * (ns * TpH[r] * (1.0 / a))  # cp D / (cp a) = D / a
        A[r, 2 * m:, :m] = kp[:, None] * Tp[r]
        A[r, 2 * m:, m:2 * m] = cp[:, None] * Tp[r]
        A[r, 2 * m:, 2 * m:] = np.diag(-(1.0 + kp * a) / (cp * a))
        B[r, 2 * m:, m:] = np.diag(np.full(2, -1.0 / a))
    return A, B


def F_of(X, D):
    m2 = 2 * m
    a = a_res[:, None]
    return (X[:, m2:] + cp[None, :] * D) / (cp[None, :] * a)


def static(x):
    """Static state for P0 at x: (K' + Ns Tp^H k/(1+ka) Tp) q = f - Ns Tp^H k/(1+ka) D."""
    f, D = inputs(x, np.full(nw, P0))
    X = np.zeros((ns, 2 * m + 2), complex)
    for r in range(ns):
        kk = kp / (1.0 + kp * a_res[r])
        Kt = Kp[r] + ns * TpH[r] @ (kk[:, None] * Tp[r])
        q = np.linalg.solve(Kt, f[r] - ns * TpH[r] @ (kk * D[r]))
        F = kk * (Tp[r] @ q + D[r])
        X[r, :m] = q
        X[r, 2 * m:] = cp * a_res[r] * F - cp * D[r]
    return X, D


def deflection(X, D, x, P):
    F = F_of(X, D)
    out = outputs(x)
    w = np.array([np.sum(oq * X[:, :m]).real + np.sum(oF * F).real for oq, oF in out])
    return w + R0 * P + WF @ P


def step_matrices(A, B, h):
    """Per group: x_{n+1} = phi x_n + (ga - gb) u_n + gb u_{n+1} for inputs linear within the step (Van Loan:
    the exponential of [[A h, B h, 0], [0, 0, I], [0, 0, 0]])."""
    n, p = A.shape[1], B.shape[2]
    phi = np.empty((ns, n, n), complex)
    ga = np.empty((ns, n, p), complex)
    gb = np.empty((ns, n, p), complex)
    for r in range(ns):
        Z = np.zeros((n + 2 * p, n + 2 * p), complex)
        Z[:n, :n] = A[r] * h
        Z[:n, n:n + p] = B[r] * h
        Z[n:n + p, n + p:] = np.eye(p)
        E = scipy.linalg.expm(Z)
        phi[r], ga[r], gb[r] = E[:n, :n], E[:n, n:n + p], E[:n, n + p:]
    return phi, ga, gb


def start(h):
    """Step matrices for h and the static state under the loads P0: (phi, ga, gb, x, X, P, z, vz)."""
    A, B = system()
    phi, ga, gb = step_matrices(A, B, h)
    x = wx0.copy()
    X, D = static(x)
    P = np.full(nw, P0)
    z = deflection(X, D, x, P) + P0 / kh
    return phi, ga, gb, x, X, P, z, np.zeros(nw)


def wheel_prediction(z, vz, az, P, h, hold):
    """(z*, a): the wheels' displacement at the end of the step is z* - a P_{n+1} [m, m/N]. ``hold``: exact for a
    load linear within the step (the track's hold); else the average-acceleration rule."""
    if hold:
        return z + h * vz + 0.5 * h * h * P0 / mw - h * h / (3 * mw) * P, h * h / (6 * mw)
    return z + h * vz + 0.25 * h * h * az + 0.25 * h * h * P0 / mw, 0.25 * h * h / mw


def wheel_update(z, vz, az, P, Pn, h, hold):
    """The wheels' (z, vz, az) at the end of the step, the loads going from P to Pn (rule as above)."""
    azn = (P0 - Pn) / mw
    if hold:
        return (z + h * vz + 0.5 * h * h * P0 / mw - h * h / (6 * mw) * (2 * P + Pn),
                vz + h * P0 / mw - 0.5 * h / mw * (P + Pn), azn)
    return z + h * vz + 0.25 * h * h * (az + azn), vz + 0.5 * h * (az + azn), azn


def run(h, seconds, substeps=1, wheel_hold=False):
    """The wheels' loads (steps, nw) over ``seconds``: contact steps h; the track in ``substeps`` exact steps
    of h / substeps each, the inputs at the sub-step positions and the wheel loads linear within the contact
    step (P_n -> P_{n+1}), so the contact solve stays one 8 x 8 system per step."""
    hs = h / substeps
    phi, ga, gb, x, X, P, z, vz = start(hs)
    az = np.zeros(nw)
    steps = round(seconds / h)
    rec = np.empty((steps, nw))
    ui_prev = unit_inputs(x)
    zero_d = np.zeros((ns, 2), complex)
    for i in range(steps):
        # track state after the step = Xs (from the P_n terms) + sum_j P_{n+1,j} Gs_j (linear in P_{n+1})
        Xs = X.copy()
        Gs = [np.zeros_like(X) for _ in range(nw)]
        ua = ui_prev
        for k in range(substeps):
            ub = unit_inputs(x + v * hs * (k + 1))
            wa, wb = 1 - k / substeps, 1 - (k + 1) / substeps  # weight of P_n at the sub-step's ends
            un_a = sum(P[j] * wa * ua[j] for j in range(nw))
            un_b = sum(P[j] * wb * ub[j] for j in range(nw))
            Xs = (np.einsum("rij,rj->ri", phi, Xs) + np.einsum("rij,rj->ri", ga - gb, un_a)
                  + np.einsum("rij,rj->ri", gb, un_b))
            for j in range(nw):
                Gs[j] = (np.einsum("rij,rj->ri", phi, Gs[j]) + np.einsum("rij,rj->ri", ga - gb, (1 - wa) * ua[j])
                         + np.einsum("rij,rj->ri", gb, (1 - wb) * ub[j]))
            ua = ub
        xn = x + v * h
        out = outputs(xn)
        # rail deflection under the wheels at the end: from Xs, plus the response to P_{n+1} (through the
        # pads' direct term D_{n+1} = sum_j P_{n+1,j} D_j(xn) too)
        wstar = np.array([np.sum(oq * Xs[:, :m]).real + np.sum(oF * F_of(Xs, zero_d)).real for oq, oF in out])
        Cm = np.zeros((nw, nw))
        for j in range(nw):
            Fj = F_of(Gs[j], ua[j][:, m:])
            for w in range(nw):
                oq, oF = out[w]
                Cm[w, j] = np.sum(oq * Gs[j][:, :m]).real + np.sum(oF * Fj).real
        Cm += R0 * np.eye(nw) + WF
        zstar, a = wheel_prediction(z, vz, az, P, h, wheel_hold)
        Pn = np.linalg.solve(np.eye(nw) / kh + a * np.eye(nw) + Cm, zstar - wstar)
        X = Xs + sum(Pn[j] * Gs[j] for j in range(nw))
        z, vz, az = wheel_update(z, vz, az, P, Pn, h, wheel_hold)
        P, x, ui_prev = Pn, xn, ua
        rec[i] = P
    return rec


def arithmetic_cost() -> None:
    """The exact step's arithmetic per step in the groups' eigenvectors, in a plain njit loop (random numbers):
    a diagonal propagation of 36 states per group, two input transforms (36 x 14) and one output transform
    (17 x 36), complex, for the 100 groups and for the 51 that the groups' Hermitian symmetry leaves."""
    from numba import njit

    @njit
    def step(lam, xi, m1, m2, vq, un, un1, q, n_steps):
        n_groups, n_states = xi.shape
        for _ in range(n_steps):
            for g in range(n_groups):
                for i in range(n_states):
                    acc = lam[g, i] * xi[g, i]
                    for j in range(un.shape[1]):
                        acc += m1[g, i, j] * un[g, j] + m2[g, i, j] * un1[g, j]
                    xi[g, i] = acc
                for o in range(vq.shape[1]):
                    acc = 0j
                    for i in range(n_states):
                        acc += vq[g, o, i] * xi[g, i]
                    q[g, o] = acc

    # inlined into each split variant below, so it takes that variant's fastmath flags
    @njit(inline="always")
    def advance_split(g, lr, li, xr, xi, m1r, m1i, m2r, m2i, ur, ui, u1r, u1i):
        """One group's diagonal propagation and its two input transforms (input matrices by columns, so the
        rows vectorise), real and imaginary parts in separate arrays."""
        for i in range(xr.shape[1]):
            ar = lr[g, i] * xr[g, i] - li[g, i] * xi[g, i]
            xi[g, i] = lr[g, i] * xi[g, i] + li[g, i] * xr[g, i]
            xr[g, i] = ar
        for j in range(ur.shape[1]):
            a, b, c, d = ur[g, j], ui[g, j], u1r[g, j], u1i[g, j]
            for i in range(xr.shape[1]):
                xr[g, i] += m1r[g, j, i] * a - m1i[g, j, i] * b + m2r[g, j, i] * c - m2i[g, j, i] * d
                xi[g, i] += m1r[g, j, i] * b + m1i[g, j, i] * a + m2r[g, j, i] * d + m2i[g, j, i] * c

    @njit(fastmath=True)
    def step_split(lr, li, xr, xi, m1r, m1i, m2r, m2i, vr, vi, ur, ui, u1r, u1i, qr, qi, n_steps):
        """The same with real and imaginary parts in separate arrays, the input matrices by columns, so the
        rows of a group vectorise."""
        n_groups, n_states = xr.shape
        for _ in range(n_steps):
            for g in range(n_groups):
                advance_split(g, lr, li, xr, xi, m1r, m1i, m2r, m2i, ur, ui, u1r, u1i)
                for o in range(vr.shape[1]):
                    sr = 0.0
                    si = 0.0
                    for i in range(n_states):
                        sr += vr[g, o, i] * xr[g, i] - vi[g, o, i] * xi[g, i]
                        si += vr[g, o, i] * xi[g, i] + vi[g, o, i] * xr[g, i]
                    qr[g, o] = sr
                    qi[g, o] = si

    from flexrail.track.residual import FAST

    @njit(fastmath=FAST)
    def step_split_ordered(lr, li, xr, xi, m1r, m1i, m2r, m2i, vr, vi, ur, ui, u1r, u1i, qr, qi, n_steps):
        """The split layout with flexrail's kernel flags (contraction, no reassociation: the sums keep their
        order, so the result does not depend on the arrays' alignment): the output transform by columns
        (``vr``, ``vi`` given as (group, state, output)), so every inner loop is element-wise over a row."""
        n_groups, n_states = xr.shape
        n_out = qr.shape[1]
        for _ in range(n_steps):
            for g in range(n_groups):
                advance_split(g, lr, li, xr, xi, m1r, m1i, m2r, m2i, ur, ui, u1r, u1i)
                for o in range(n_out):
                    qr[g, o] = 0.0
                    qi[g, o] = 0.0
                for i in range(n_states):
                    a, b = xr[g, i], xi[g, i]
                    for o in range(n_out):
                        qr[g, o] += vr[g, i, o] * a - vi[g, i, o] * b
                        qi[g, o] += vr[g, i, o] * b + vi[g, i, o] * a

    def split_parts(arrays, by_columns):
        """Real and imaginary parts of each array, in turn; those at the indices ``by_columns`` transposed."""
        out = []
        for k, a in enumerate(arrays):
            a = np.swapaxes(a, 1, 2) if k in by_columns else a
            out += [np.ascontiguousarray(a.real), np.ascontiguousarray(a.imag)]
        return tuple(out)

    rng = np.random.default_rng(0)

    def c(*shape):
        return (rng.standard_normal(shape) + 1j * rng.standard_normal(shape)) * 0.01

    n_states, n_in, n_out = 36, 14, 17
    for n_groups in (100, 51):
        args = (c(n_groups, n_states), c(n_groups, n_states), c(n_groups, n_states, n_in), c(n_groups, n_states, n_in),
                c(n_groups, n_out, n_states), c(n_groups, n_in), c(n_groups, n_in), c(n_groups, n_out))
        split = split_parts(args, (2, 3))  # the input matrices by columns
        ordered = split_parts(args, (2, 3, 4))  # ... and the output matrix too
        macs = n_groups * (n_states * (1 + 2 * n_in) + n_out * n_states)
        for name, fn, a in (("complex", step, args), ("split, fastmath", step_split, split),
                            ("split, kernel flags (no reassociation)", step_split_ordered, ordered)):
            fn(*a, 2)
            best = min(_timed(fn, a, 2000) for _ in range(5))
            print(f"{n_groups} groups, {name}: {best * 1e6:.1f} us per step ({macs} complex multiply-adds, "
                  f"{best / macs * 1e9:.2f} ns each)")


def _timed(step, args, n_steps):
    t0 = time.perf_counter()
    step(*args, n_steps)
    return (time.perf_counter() - t0) / n_steps


def main() -> None:
    parser = argparse.ArgumentParser(description="exact track step with an implicit contact: lines against dt")
    parser.add_argument("dt", type=float, nargs="*", help="steps [s]; the last one is the reference (e.g. 2.5e-5)")
    parser.add_argument("--cost", action="store_true", help="time the exact step's arithmetic per step (njit)")
    parser.add_argument("--substeps", type=int, default=1,
                        help="track sub-steps per contact step (inputs at the sub-step positions, loads linear)")
    parser.add_argument("--wheel-hold", action="store_true",
                        help="the wheels exact for a load linear within the step (default: average acceleration)")
    args = parser.parse_args()
    if args.cost:
        arithmetic_cost()
    if not args.dt:
        return
    fs = v / spec.sleeper.spacing
    rows = []
    for h in args.dt:
        t0 = time.time()
        f = run(h, 0.6, args.substeps, args.wheel_hold)
        rows.append((h, [BT._amplitude(f[int(0.2 / h):], h, k * fs) for k in (1, 2)], time.time() - t0))
    ref = rows[-1][1]
    print("dt [s] | fs [N] | 2fs [N] | fs vs last | 2fs vs last | wall [s]")
    for h, (a1, a2), wall in rows:
        e1, e2 = 100 * (a1 / ref[0] - 1), 100 * (a2 / ref[1] - 1)
        print(f"{h:g} | {a1:.2f} | {a2:.2f} | {e1:+.2f} % | {e2:+.2f} % | {wall:.0f}")


if __name__ == "__main__":
    main()
