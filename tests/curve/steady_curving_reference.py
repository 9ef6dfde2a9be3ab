"""Independent reference: linear quasi-static (steady-state) curving of a two-axle bogie.

The classical linear theory of curving by creep forces (Boocock 1969; Wickens 2003; the curving chapter of
Iwnicki's Handbook; docs/references.md [Boocock1969], [Wickens2003], [Iwnicki2006]) written out here from
its assumptions, not from flexrail's code: conical wheels (effective conicity lambda, rolling radii
r0 +- lambda y), linear Kalker creep (f11 longitudinal, f22 lateral per wheel; no saturation), the lateral
gravitational stiffness k_g of the wheelset and the lateral force of the spin creepages (k_sp, below), a rigid bogie frame on linear primary springs,
the body loads entering only through the uncompensated lateral acceleration a_q, constant wheel loads.

Curvilinear coordinates (docs/theory/curves.md): each body's lateral offset y from the track centre line
and yaw psi from the local track tangent, Zhai's axes (X forward, Y right, Z down, yaw + nose right),
signed curvature kappa (+ right-hand curve), a_q signed like kappa when the cant is deficient. Wheelset i
sits at x_i = +a (leading) and -a (trailing) of the bogie centre. In the bogie's tangent frame the track
under wheelset i is shifted by the versine kappa x_i^2 / 2 and turned by kappa x_i, so the primary
deflections are

    dy_i   = y_i + kappa x_i^2 / 2 - y_b - x_i psi_b,        dpsi_i = psi_i + kappa x_i - psi_b.

Steady creepages of wheel sigma (-1 left, +1 right), the wheelset yawing at v kappa with the track:
xi_x = -sigma (b0 kappa + lambda y / r0), xi_y = -psi; forces on the wheel F = -f xi. Equilibrium:

    wheelset lateral:  2 f22 psi_i - (k_g - k_sp) y_i - k_y dy_i - m_w a_q = 0
    wheelset yaw:     -2 f11 b0 (b0 kappa + lambda y_i / r0) - k_psi dpsi_i = 0
    bogie lateral:     sum_i k_y dy_i - m_b a_q = 0
    bogie yaw:         sum_i (x_i k_y dy_i + k_psi dpsi_i) - k_s (psi_b + kappa x_c) = 0

Spin creep: a wheel of contact angle delta rolling at Omega has the spin creepage xi_sp = -sigma sin(delta) / r0
(about the rail-ward normal), and Kalker's linear law gives it the lateral force -f23 xi_sp (f23 = G (ab)^1.5 C23).
Centred, the two wheels' forces cancel; offset by y, delta_R and delta_L differ and the wheelset gets
(f23 / r0)(sin delta_R - sin delta_L) = +k_sp y, with k_sp = (f23 / r0) d(sin delta_R - sin delta_L)/dy: it acts
with the offset, against the gravitational stiffness (derived here from the two wheels' spin creepages and
Kalker's linear law, with flexrail's sign of the spin about the rail-ward normal). The spin moments (f23 xi_y, f33 xi_sp: < 1 % of the yaw terms at these
offsets) and the curvature's spin kappa cos(delta) (a few N) are left out.

k_y = 2 k_y,box and k_psi = 2 k_x,box d^2 per wheelset (two axle boxes at +-d); m_b the mass the bogie frame
carries besides its wheelsets (frame + half the car body); k_s the secondary yaw stiffness to a car body that
keeps the chord of its bogie centres (x_c = +-lc), 0 to leave it out.

Inputs from a flexrail spec (:func:`inputs_from_spec`, used by the kernel integration to validate against
this reference): vehicle.geometry.wheel_radius (r0), half_rolling_circle_distance (b0), half_wheelbase (a),
half_bogie_distance (lc), vehicle.primary.kx, ky, semi_span (d), vehicle.secondary.kx, semi_span,
vehicle.carbody/bogie/wheelset masses, and from the contact geometry of contact.* at the centred wheelset:
lambda (slope of delta_r / 2), k_g (W/2 d(tan delta_R - tan delta_L)/dy), k_sp and f11, f22 (Kalker C11, C22 at the
Hertz patch of the static wheel load: f = G a b C).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

G_STD = 9.81  # the model's g (flexrail.constants.GRAVITY), so that Q0 is the simulated static wheel load


@dataclass(frozen=True)
class BogieParams:
    r0: float          # [m] nominal rolling radius
    b0: float          # [m] half distance of the contact points
    conicity: float    # [1] lambda
    a: float           # [m] half wheelbase
    f11: float         # [N] longitudinal creep coefficient per wheel
    f22: float         # [N] lateral creep coefficient per wheel
    k_y: float         # [N/m] primary lateral stiffness per wheelset
    k_psi: float       # [N m/rad] primary yaw stiffness per wheelset
    k_g: float = 0.0   # [N/m] lateral gravitational stiffness per wheelset
    k_sp: float = 0.0  # [N/m] lateral spin-creep stiffness per wheelset (a force +k_sp y, opposing k_g)
    m_w: float = 0.0   # [kg] wheelset mass
    m_b: float = 0.0   # [kg] mass carried by the frame besides the wheelsets (frame + car body share)
    k_s: float = 0.0   # [N m/rad] secondary yaw stiffness to the car body
    x_c: float = 0.0   # [m] bogie centre's X in the car (+lc leading bogie)

    def with_(self, **kw) -> "BogieParams":
        return replace(self, **kw)


@dataclass(frozen=True)
class BogieSolution:
    y: np.ndarray       # (2,) wheelset lateral offsets [m], leading first
    psi: np.ndarray     # (2,) wheelset angles of attack [rad]
    y_b: float          # [m]
    psi_b: float        # [rad]
    fx: np.ndarray      # (2, 2) longitudinal creep force on each wheel [N], [wheelset, side (left, right)]
    fy: np.ndarray      # (2, 2) lateral creep force on each wheel [N]
    f_grav: np.ndarray  # (2,) gravitational lateral force on each wheelset [N]

    @property
    def rail_lateral(self) -> np.ndarray:
        """Total lateral force of the rails on each wheelset (creep + gravitational) [N]."""
        return self.fy.sum(axis=1) + self.f_grav


def solve_bogie(p: BogieParams, kappa: float, a_q: float = 0.0) -> BogieSolution:
    """Steady curving of the bogie on a curve of signed curvature ``kappa`` with uncompensated ``a_q``."""
    x = np.array([p.a, -p.a])
    A = np.zeros((6, 6))
    b = np.zeros(6)
    yb, pb = 4, 5
    for i in range(2):
        iy, ip = 2 * i, 2 * i + 1
        # lateral: 2 f22 psi - (k_g - k_sp) y - k_y (y + kappa x^2/2 - y_b - x psi_b) - m_w a_q = 0
        A[iy, ip] += 2 * p.f22
        A[iy, iy] += -p.k_g + p.k_sp - p.k_y
        A[iy, yb] += p.k_y
        A[iy, pb] += p.k_y * x[i]
        b[iy] = p.k_y * kappa * x[i] ** 2 / 2 + p.m_w * a_q
        # yaw: -2 f11 b0 (b0 kappa + lambda y / r0) - k_psi (psi + kappa x - psi_b) = 0
        A[ip, iy] += -2 * p.f11 * p.b0 * p.conicity / p.r0
        A[ip, ip] += -p.k_psi
        A[ip, pb] += p.k_psi
        b[ip] = 2 * p.f11 * p.b0 ** 2 * kappa + p.k_psi * kappa * x[i]
        # bogie lateral: sum k_y dy_i = m_b a_q
        A[yb, iy] += p.k_y
        A[yb, yb] -= p.k_y
        A[yb, pb] -= p.k_y * x[i]
        b[yb] -= p.k_y * kappa * x[i] ** 2 / 2
        # bogie yaw: sum (x k_y dy + k_psi dpsi) - k_s (psi_b + kappa x_c) = 0
        A[pb, iy] += x[i] * p.k_y
        A[pb, yb] -= x[i] * p.k_y
        A[pb, pb] -= x[i] ** 2 * p.k_y
        b[pb] -= x[i] * p.k_y * kappa * x[i] ** 2 / 2
        A[pb, ip] += p.k_psi
        A[pb, pb] -= p.k_psi
        b[pb] -= p.k_psi * kappa * x[i]
    b[yb] += p.m_b * a_q
    A[pb, pb] -= p.k_s
    b[pb] += p.k_s * kappa * p.x_c
    u = np.linalg.solve(A, b)
    y, psi = u[[0, 2]], u[[1, 3]]
    return BogieSolution(y, psi, float(u[yb]), float(u[pb]), *_forces(p, kappa, y, psi))


def _forces(p: BogieParams, kappa: float, y: np.ndarray, psi: np.ndarray):
    sigma = np.array([-1.0, 1.0])
    xi_x = -sigma[None, :] * (p.b0 * kappa + p.conicity * y[:, None] / p.r0)
    xi_y = -np.repeat(psi[:, None], 2, axis=1)
    return -p.f11 * xi_x, -p.f22 * xi_y, -(p.k_g - p.k_sp) * y


def solve_free_wheelset(p: BogieParams, kappa: float, a_q: float = 0.0) -> tuple[float, float]:
    """(y, psi) of a single wheelset with no suspension (its own mass m_w under a_q)."""
    A = np.array([[-p.k_g + p.k_sp, 2 * p.f22], [-2 * p.f11 * p.b0 * p.conicity / p.r0, 0.0]])
    b = np.array([p.m_w * a_q, 2 * p.f11 * p.b0 ** 2 * kappa])
    y, psi = np.linalg.solve(A, b)
    return float(y), float(psi)


# --- closed forms (derived by hand from the equations above; docs/theory/curves.md section 4) ----------

def pure_rolling_offset(p: BogieParams, kappa: float) -> float:
    """y0 = -r0 b0 kappa / lambda: the rolling-radius difference matches the rail-length difference."""
    return -p.r0 * p.b0 * kappa / p.conicity


def flexible_bogie_closed_form(p: BogieParams, kappa: float) -> tuple[np.ndarray, np.ndarray, float]:
    """(y, psi, psi_b) for k_g = 0, a_q = 0, k_s = 0: psi_1 = -psi_2 = -kappa a / (1 + 4 f11 f22 b0 lambda
    (a^2/k_psi + 1/k_y) / (r0 k_psi)), mean offset (r0/lambda)(a f22 psi_1 / (f11 b0) - b0 kappa),
    y_1 - y_2 = 4 f22 psi_1 (a^2/k_psi + 1/k_y), psi_b = 2 a f22 psi_1 / k_psi."""
    c = p.a ** 2 / p.k_psi + 1 / p.k_y
    p1 = -kappa * p.a / (1 + 4 * p.f11 * p.f22 * p.b0 * p.conicity * c / (p.r0 * p.k_psi))
    mean = p.r0 / p.conicity * (p.a * p.f22 * p1 / (p.f11 * p.b0) - p.b0 * kappa)
    half = 2 * p.f22 * p1 * c
    return np.array([mean + half, mean - half]), np.array([p1, -p1]), 2 * p.a * p.f22 * p1 / p.k_psi


def rigid_bogie_closed_form(p: BogieParams, kappa: float, a_q: float, m_total: float) -> tuple[np.ndarray, np.ndarray]:
    """(y, psi) of a rigid bogie (k_y, k_psi -> infinity), k_g = 0: psi_b = m_total a_q / (4 f22),
    psi_1,2 = psi_b -+ kappa a, y_1,2 = -(r0 kappa / lambda)(b0 + f22 a^2 / (f11 b0)) +- a psi_b."""
    psi_b = m_total * a_q / (4 * p.f22)
    mean = -(p.r0 * kappa / p.conicity) * (p.b0 + p.f22 * p.a ** 2 / (p.f11 * p.b0))
    return np.array([mean + p.a * psi_b, mean - p.a * psi_b]), np.array([psi_b - kappa * p.a, psi_b + kappa * p.a])


# --- inputs from a flexrail spec --------------------------------------------------------------------------

def inputs_from_spec(spec, *, secondary_yaw: bool = True) -> BogieParams:
    """The reference's parameters for the leading bogie of ``spec`` (docstring of this module lists them)."""
    from flexrail.contact.geometry import F_CURV_A, F_CURV_B, contact_points, place_pair
    from flexrail.contact.hertz import hertz_semi_axes
    from flexrail.contact.kalker import kalker_table
    from flexrail.contact.profiles import get_rail_profile, get_wheel_profile
    from flexrail.contact.wheelset_geometry import geometry_functions

    v, c = spec.vehicle, spec.contact
    g = v.geometry
    m_w, m_frame, m_car = v.wheelset.mass, v.bogie.mass, v.carbody.mass
    wheel_load = (m_car / 8 + m_frame / 4 + m_w / 2) * G_STD  # static wheel load Q0 [N]
    ys = np.linspace(-1e-3, 1e-3, 21)
    gf = geometry_functions(c.wheel_profile, c.rail_profile, cant=c.rail_cant, gauge=c.gauge,
                            flange_back_spacing=c.flange_back_spacing, wheel_radius=g.wheel_radius,
                            half_rolling_circle_distance=g.half_rolling_circle_distance, y=ys)
    lam = float(np.polyfit(ys, gf["delta_r"].values / 2, 1)[0])
    tan_diff = np.tan(gf["contact_angle_right"].values) - np.tan(gf["contact_angle_left"].values)
    k_g = float(wheel_load * np.polyfit(ys, tan_diff, 1)[0])  # (W/2) d(...)/dy with W = 2 Q0
    geo = place_pair(get_wheel_profile(c.wheel_profile, flange_back=c.wheel_flange_back_offset),
                     get_rail_profile(c.rail_profile), cant=c.rail_cant, gauge=c.gauge,
                     flange_back_spacing=c.flange_back_spacing, wheel_radius=g.wheel_radius,
                     half_rolling_circle_distance=g.half_rolling_circle_distance)
    pt = contact_points(geo, 1, 0.0, 0.0)
    k = int(np.argmin(pt[:, 0]))
    sa, sb = hertz_semi_axes(pt[k, F_CURV_A], pt[k, F_CURV_B], wheel_load, c.young_modulus, c.poisson_ratio)
    C = kalker_table(sa / sb, c.poisson_ratio)
    gab = c.shear_modulus * sa * sb
    sin_diff = np.sin(gf["contact_angle_right"].values) - np.sin(gf["contact_angle_left"].values)
    f23 = c.shear_modulus * (sa * sb) ** 1.5 * C[2]
    k_sp = float(f23 / g.wheel_radius * np.polyfit(ys, sin_diff, 1)[0])
    k_s = 2 * v.secondary.kx * v.secondary.semi_span ** 2 if secondary_yaw else 0.0
    return BogieParams(r0=g.wheel_radius, b0=g.half_rolling_circle_distance, conicity=lam, a=g.half_wheelbase,
                       f11=gab * C[0], f22=gab * C[1], k_y=2 * v.primary.ky, k_psi=2 * v.primary.kx * v.primary.semi_span ** 2,
                       k_g=k_g, k_sp=k_sp, m_w=m_w, m_b=m_frame + m_car / 2, k_s=k_s, x_c=g.half_bogie_distance)
