"""Creepages at a wheel-rail contact point and creep forces: Kalker linear, Shen-Hedrick-Elkins,
FASTSIM (Kalker's simplified theory) and Polach's method.

**Contact frame** (right-handed, ~ track frame at delta = 0): t1 = X (forward);
t2 = (0, cos delta, -sigma sin delta) (lateral, ~ +Y); n = (0, sigma sin delta, cos delta)
(normal from the wheel into the rail, ~ +Z down); sigma = +1 right wheel, -1 left wheel; delta in
the per-wheel convention of geometry.py.

**Creepages** (reference speed V, the forward speed):
  v_rel = v_W + omega x rho - v_R,   xi_x = v_rel . t1 / V,  xi_y = v_rel . t2 / V,
  xi_sp = (omega - omega_R) . n / V   [1/m],
where v_W is the wheel-centre velocity (must contain the wheelset's yaw-rate contribution),
rho = (x_lead, rho_y, rho_z) the wheel centre -> contact point vector (geometry F_RHO_*),
omega = -Omega a + (roll_rate, 0, yaw_rate), Omega > 0 the spin speed (V / r0 for free rolling),
a = (-sin psi cos phi, cos psi cos phi, sin phi) the axle direction (yaw psi, roll phi), and
v_R, omega_R the rail's velocity at the contact point (rail angular velocity neglected). For a
free-rolling centred wheel: xi_x = 1 - r Omega / V, xi_y ~ (y' - r phi' - V psi) / V,
xi_sp ~ -sigma sin(delta) / r0 + yaw_rate cos(delta) / V, the classic small-angle forms.

**Forces** on the wheel along t1, t2 and the spin moment about n (Kalker linear, docs/references.md [Kalker1990]):
  Fx = -f11 xi_x,  Fy = -f22 xi_y - f23 xi_sp,  Mz = f23 xi_y - f33 xi_sp,
  f11 = G a b C11, f22 = G a b C22, f23 = G (ab)^1.5 C23, f33 = G (ab)^2 C33.
SHE saturation (docs/references.md [Shen1983]): F = |(Fx, Fy)|, F' = mu N [u - u^2/3 + u^3/27] with u = F/(mu N)
for u <= 3, F' = mu N beyond; all three (Fx, Fy, Mz) are scaled by eps = F'/F (eps = 1 for F -> 0).

**FASTSIM** (Kalker 1982, simplified theory; :func:`fastsim`): surface displacement u = L p with
Kalker's flexibilities L1 = 8a/(3 G C11), L2 = 8a/(3 G C22), L3 = pi a sqrt(a/b)/(4 G C23) (each
chosen so that full adhesion reproduces f11, f22, f23) combined, as in FASTSIM, into one weighted mean
L = (|xi_x| L1 + |xi_y| L2 + c |xi_sp| L3)/(|xi_x| + |xi_y| + c |xi_sp|), c = sqrt(ab); parabolic bound
g = (2 mu N/(pi a b)) (1 - x^2/a^2 - y^2/b^2); leading edge at x = +a(y) (forward rolling). Along each
strip the traction is marched from the leading edge with dp_x = -(xi_x - xi_sp y) dx/L,
dp_y = -(xi_y + xi_sp x) dx/L and, where |p| > g, scaled back onto the bound (slip).
Fx, Fy, Mz = integrals of p_x, p_y, x p_y - y p_x. Discretisation: FASTSIM_NY Gauss-Legendre strips
in y, FASTSIM_NX equal elements per strip, element-mean traction and bound; local scalars only.

**Polach** (Polach 1999, 2005, k_A = k_S = 1; :func:`polach`): s_yC = xi_y + xi_sp a if that
raises |xi_y|, else xi_y; s_C = |(xi_x, s_yC)|, s = |(xi_x, xi_y)|;
c_jj = |(C11 xi_x, C22 xi_y)| / s; eps = pi G a b c_jj s_C / (4 mu N);
F = (2 mu N/pi) [eps/(1 + eps^2) + atan eps]; Fx = -F xi_x/s_C, Fy = -F xi_y/s_C + F_yS with
K = 1 + 6.3 (1 - exp(-a/b)), eps_M = (8/3) G b sqrt(ab) C23 s_C / (K mu N), delta = (eps_M^2 - 1)/(eps_M^2 + 1),
K_M = (1/3)(1 - delta^2)^1.5 - eps_M (delta^3/3 - delta^2/2 + 1/6) = 2 eps_M/(3 (1 + eps_M^2)^2),
F_yS = -(9/16) a mu N K K_M xi_sp/s_C.
Polach gives no spin moment: Mz is Kalker's linear moment scaled by F / F_lin, F_lin = 4 mu N eps / pi.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from flexrail._jit import NO_NRT

CREEP_KALKER_LINEAR, CREEP_SHE, CREEP_FASTSIM, CREEP_POLACH = 0, 1, 2, 3
CREEP_MODELS = {"kalker_linear": CREEP_KALKER_LINEAR, "she": CREEP_SHE, "fastsim": CREEP_FASTSIM,
                "polach": CREEP_POLACH}

# FASTSIM discretisation (docs/validation/creep_laws.md): Kalker's marching is first-order accurate in
# the slip area; 16 strips x 32 elements keep |F| within 1e-3 mu N of the converged simplified theory
# without spin and within 0.017 mu N with strong spin (xi_sp sqrt(ab) up to 3x the saturation creepage),
# at about 2 us per call; 20 x 20 costs as much and errs twice as much with spin
FASTSIM_NY, FASTSIM_NX = 16, 32   # NY even: the strips are marched in +-y pairs
_GL_T, _GL_W = np.polynomial.legendre.leggauss(FASTSIM_NY)   # strip centres y = b t, weights b w
_GL_T = np.ascontiguousarray(_GL_T)
_GL_W = np.ascontiguousarray(_GL_W)


@njit(**NO_NRT, cache=True)
def creepages(V, vw_x, vw_y, vw_z, roll_rate, yaw_rate, spin, yaw, roll, x_lead, rho_y, rho_z, delta, side,
              vr_y, vr_z, out):
    """Fill out[0:3] = xi_x, xi_y, xi_sp [-, -, 1/m] (see module docstring for every symbol)."""
    sigma = 1.0 if side == 1 else -1.0
    cps, sps, cph, sph = math.cos(yaw), math.sin(yaw), math.cos(roll), math.sin(roll)
    wx = -spin * (-sps * cph) + roll_rate
    wy = -spin * (cps * cph)
    wz = -spin * sph + yaw_rate
    vx = vw_x + wy * rho_z - wz * rho_y
    vy = vw_y + wz * x_lead - wx * rho_z - vr_y
    vz = vw_z + wx * rho_y - wy * x_lead - vr_z
    cd, sd = math.cos(delta), math.sin(delta)
    out[0] = vx / V
    out[1] = (vy * cd - sigma * vz * sd) / V
    out[2] = (sigma * wy * sd + wz * cd) / V


@njit(**NO_NRT, cache=True)
def she_factor(F, mu_n):
    """Shen-Hedrick-Elkins ratio F'/F (1 for F -> 0)."""
    if F <= 1e-12 * max(mu_n, 1.0):
        return 1.0
    u = F / mu_n
    if u >= 3.0:
        return mu_n / F
    return mu_n * (u - u * u / 3.0 + u ** 3 / 27.0) / F


@njit(**NO_NRT, cache=True)
def fastsim_flexibilities(a, b, G, C11, C22, C23):
    """Kalker's flexibilities (L1, L2, L3) [m/Pa]: full adhesion in the simplified
    theory then gives exactly f11 = G a b C11 (Fx = -8 a^2 b xi_x/(3 L1)), f22 and
    f23 = G (ab)^1.5 C23 (Fy = -pi a^3 b xi_sp/(4 L3))."""
    return 8.0 * a / (3.0 * G * C11), 8.0 * a / (3.0 * G * C22), math.pi * a * math.sqrt(a / b) / (4.0 * G * C23)


@njit(**NO_NRT, cache=True)
def fastsim(xi_x, xi_y, xi_sp, N, a, b, G, C, mu, out):
    """FASTSIM (Kalker's simplified theory): out[0:3] = Fx, Fy [N], Mz [N m] on the wheel.

    Arguments as :func:`creep_forces` (C[0:3] = C11, C22, C23 set the flexibilities; C33 is not
    used: the simplified theory gives its own spin moment). As in Kalker's FASTSIM one flexibility,
    the mean L = (|xi_x| L1 + |xi_y| L2 + c |xi_sp| L3) / (|xi_x| + |xi_y| + c |xi_sp|), c = sqrt(ab),
    serves all three creepages: the linear limit is Kalker's exactly for each pure creepage (between
    the L1 and L2 predictions for combined ones), and in full slip the traction opposes the rigid
    slip. Each of the FASTSIM_NY strips (Gauss points y_i = b t_i) is cut into FASTSIM_NX equal
    elements of length dx = 2 a(y)/NX; the
    traction is the element mean, marched from the leading edge x = a(y) with the exact increments
    of the adhesion solution, and capped by the element mean of the parabolic bound. In adhesion
    (polynomial traction) the x-sums are exact, and the Gauss sums in y are exact for Fx, Fy(xi_x,
    xi_y), to 2e-6 for Fy(xi_sp) and the full-slip magnitude. No arrays are allocated.
    """
    L1, L2, L3 = fastsim_flexibilities(a, b, G, C[0], C[1], C[2])
    c = math.sqrt(a * b)
    den = abs(xi_x) + abs(xi_y) + c * abs(xi_sp)
    if den == 0.0:
        out[0] = out[1] = out[2] = 0.0
        return
    L = (abs(xi_x) * L1 + abs(xi_y) * L2 + c * abs(xi_sp) * L3) / den   # weighted mean flexibility
    ga = 2.0 * mu * N / (math.pi * a * b) / (a * a)   # bound = ga (a(y)^2 - x^2): mu p_z, parabolic
    cy = -xi_y / L
    cs = -xi_sp / L
    cl = -xi_x / L
    nx = FASTSIM_NX
    fx = fy = mz = 0.0
    # the strips at +y and -y (symmetric Gauss points) share a(y), dx and the bound: march them together
    for i in range(FASTSIM_NY // 2):
        t = _GL_T[FASTSIM_NY - 1 - i]
        y = b * t
        ay = a * math.sqrt(1.0 - t * t)
        dx = 2.0 * ay / nx
        ca = cl - cs * y   # dp_x/d(march) on the strip at +y
        cb = cl + cs * y   # ... at -y
        dx12 = dx * dx / 12.0
        # first element: mean over [ay - dx, ay] of the adhesion traction from p = 0 at x = ay
        x = ay - 0.5 * dx
        pxa = ca * 0.5 * dx
        pxb = cb * 0.5 * dx
        pya = pyb = cy * 0.5 * dx + cs * 0.5 * (ay * ay - x * x - dx12)
        sx = sy = sm = 0.0
        for j in range(nx):
            if j > 0:   # element means: the same increments as point values (dx constant)
                xn = x - dx
                inc = (cy + cs * 0.5 * (x + xn)) * dx
                pxa += ca * dx
                pxb += cb * dx
                pya += inc
                pyb += inc
                x = xn
            g = ga * (ay * ay - x * x - dx12)   # element mean of the bound
            gg = g * g
            pp = pxa * pxa + pya * pya
            if pp > gg:
                r = g / math.sqrt(pp)
                pxa *= r
                pya *= r
            pp = pxb * pxb + pyb * pyb
            if pp > gg:
                r = g / math.sqrt(pp)
                pxb *= r
                pyb *= r
            sx += pxa + pxb
            sy += pya + pyb
            sm += x * (pya + pyb) - y * (pxa - pxb)
        w = b * _GL_W[FASTSIM_NY - 1 - i] * dx
        fx += w * sx
        fy += w * sy
        mz += w * sm
    out[0], out[1], out[2] = fx, fy, mz


@njit(**NO_NRT, cache=True)
def polach(xi_x, xi_y, xi_sp, N, a, b, G, C, mu, out):
    """Polach's method (1999/2005, reduction factors k_A = k_S = 1): out[0:3] = Fx, Fy, Mz.

    Arguments as :func:`creep_forces`. Closed form (module docstring): the saturation
    F = (2 mu N/pi)(eps/(1+eps^2) + atan eps) of the gradient eps of the tangential stress in the
    adhesion area, the spin part via the replaced lateral creepage s_yC. Mz (not given by Polach)
    is Kalker's linear moment times F/F_lin.
    """
    s_yc = xi_y + xi_sp * a
    if abs(s_yc) <= abs(xi_y):
        s_yc = xi_y
    s_c = math.sqrt(xi_x * xi_x + s_yc * s_yc)
    if s_c == 0.0:
        out[0] = out[1] = out[2] = 0.0
        return
    mu_n = mu * N
    s = math.sqrt(xi_x * xi_x + xi_y * xi_y)
    if s > 0.0:
        c_jj = math.sqrt((C[0] * xi_x) ** 2 + (C[1] * xi_y) ** 2) / s
    else:
        c_jj = C[1]   # pure spin: the limit xi_y -> 0 (multiplies xi_x = xi_y = 0 below)
    eps = math.pi * G * a * b * c_jj * s_c / (4.0 * mu_n)
    f = 2.0 * mu_n / math.pi * (eps / (1.0 + eps * eps) + math.atan(eps))
    ratio = 1.0 if eps < 1e-8 else f * math.pi / (4.0 * mu_n * eps)   # F / F_lin
    kab = 1.0 + 6.3 * (1.0 - math.exp(-a / b))
    eps_m = 8.0 * G * b * math.sqrt(a * b) * C[2] * s_c / (3.0 * kab * mu_n)
    # Polach's K_M = (1/3)(1 - d^2)^1.5 - eps_m (d^3/3 - d^2/2 + 1/6), d = (eps_m^2 - 1)/(eps_m^2 + 1),
    # is identically 2 eps_m / (3 (1 + eps_m^2)^2): this form has no cancellation at large eps_m
    k_m = 2.0 * eps_m / (3.0 * (1.0 + eps_m * eps_m) ** 2)
    f_ys = -9.0 / 16.0 * a * mu_n * kab * k_m * xi_sp / s_c
    ab = a * b
    out[0] = -f * xi_x / s_c
    out[1] = -f * xi_y / s_c + f_ys
    out[2] = ratio * (G * ab ** 1.5 * C[2] * xi_y - G * ab * ab * C[3] * xi_sp)


@njit(**NO_NRT, cache=True)
def creep_forces(xi_x, xi_y, xi_sp, N, a, b, G, C, mu, model, out):
    """Fill out[0:3] = Fx, Fy [N], Mz [N m] on the wheel in the contact frame.

    C: (4,) Kalker coefficients C11, C22, C23, C33 (:func:`kalker_coefficients` for a/b and nu);
    G: shear modulus [Pa]; a, b: semi-axes along/across rolling [m]; N: normal force [N].
    model: CREEP_KALKER_LINEAR (0), CREEP_SHE (1), CREEP_FASTSIM (2, :func:`fastsim`) or
    CREEP_POLACH (3, :func:`polach`); an unknown code raises ValueError, as do G <= 0, mu <= 0 or
    C11, C22, C23 <= 0 for FASTSIM and Polach. N <= 0 (or a, b <= 0) gives zero forces.
    """
    if model < 0 or model > CREEP_POLACH:
        raise ValueError("creep_forces: unknown creep model code (0 kalker_linear, 1 she, 2 fastsim, 3 polach)")
    if N <= 0.0 or a <= 0.0 or b <= 0.0:
        out[0] = out[1] = out[2] = 0.0
        return
    if model >= CREEP_FASTSIM:
        if not (G > 0.0 and mu > 0.0 and C[0] > 0.0 and C[1] > 0.0 and C[2] > 0.0):
            raise ValueError("creep_forces: FASTSIM and Polach need G > 0, mu > 0 and C11, C22, C23 > 0")
        if model == CREEP_FASTSIM:
            fastsim(xi_x, xi_y, xi_sp, N, a, b, G, C, mu, out)
        else:
            polach(xi_x, xi_y, xi_sp, N, a, b, G, C, mu, out)
        return
    ab = a * b
    f11, f22 = G * ab * C[0], G * ab * C[1]
    f23, f33 = G * ab ** 1.5 * C[2], G * ab * ab * C[3]
    fx = -f11 * xi_x
    fy = -f22 * xi_y - f23 * xi_sp
    mz = f23 * xi_y - f33 * xi_sp
    eps = 1.0
    if model == CREEP_SHE:
        eps = she_factor(math.sqrt(fx * fx + fy * fy), mu * N)
    out[0], out[1], out[2] = eps * fx, eps * fy, eps * mz
