"""The static equilibrium at the start with a wheel defect on one side (a left-right asymmetric start)."""

import numpy as np
import pytest

from flexrail import load_config
from flexrail.constants import GRAVITY
from flexrail.solver.build import build_simulation
from flexrail.solver.equilibrium import initial_state
from flexrail.vehicle.layout import SPIN, VehicleLayout

ONE_SIDED = {
    # 0.5 mm of first-order out-of-roundness, its deepest point at the contact at the start
    "out_of_round": '{kind="out_of_round",wheelset=0,side="left",orders=[1],amplitudes=[0.5e-3]}',
    # a rounded 60 mm flat centred at the contact at the start (the default angle 0)
    "rounded_flat": '{kind="wheel_flat",wheelset=0,side="left",shape="rounded",length=0.06}',
}


@pytest.mark.parametrize("defect", sorted(ONE_SIDED))
def test_one_sided_wheel_defect_at_the_contact_starts_in_equilibrium(defect):
    # Before the equilibrium was solved on forces, both starts failed ("static equilibrium not found",
    # the car body's yaw stalled at 0.0027 rad/s^2 = 5.6 kN m of residual moment).
    spec = load_config(overrides=["solver.duration=0.01", f"excitation.defects=[{ONE_SIDED[defect]}]"])
    sim = build_simulation(spec)
    st, ws, _ = initial_state(sim)
    v = spec.vehicle
    weight = GRAVITY * (v.carbody.mass + 2 * v.bogie.mass + 4 * v.wheelset.mass)
    # Independent check: the wheel loads carry the vehicle's weight (sum of the bodies' masses times
    # g, from the spec). 1e-6: the solver's force tolerance is 1e-6 P0 per DOF, far below.
    assert abs(np.sum(ws.fz) - weight) < 1e-6 * weight
    # The defect is felt: the defective wheel's load differs from its partner's by more than the
    # symmetric start's round-off (0.5 mm of radius on a 1.35e9 N/m Hertz spring in series with the
    # track moves hundreds of newtons).
    assert abs(ws.fz[0] - ws.fz[1]) > 100.0
    # Every DOF but the spins (no static stiffness) is at rest: residual generalised force below
    # the solver's tolerance, 1e-6 P0 [N or N m].
    layout = VehicleLayout(sim.vehicle.n_modes)
    spins = layout.dofs(SPIN, range(3, 7))
    force = np.delete(st.av / sim.kvehicle.inv_mass, spins)
    assert np.max(np.abs(force)) < 1e-6 * sim.vehicle.static_wheel_load

