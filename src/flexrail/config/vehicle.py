"""Vehicle spec: car body, bogie frames, rigid wheelset inertia, suspensions and geometry.

Coordinates follow Zhai: X forward, Y lateral to the right, Z vertical downward. Heights are
positive distances; the vertical positions they describe are resolved by the vehicle model.
"""

from __future__ import annotations

from pydantic import model_validator

from flexrail.config.base import Spec
from flexrail.config.units import F, Q


class BodySpec(Spec):
    """A rigid body with mass and principal moments of inertia (roll, pitch, yaw)."""

    mass: Q("kg") = F(..., "body mass", gt=0)
    roll_inertia: Q("kg m^2") = F(..., "moment of inertia about X (roll)", gt=0)
    pitch_inertia: Q("kg m^2") = F(..., "moment of inertia about Y (pitch)", gt=0)
    yaw_inertia: Q("kg m^2") = F(..., "moment of inertia about Z (yaw)", gt=0)


class WheelsetInertiaSpec(Spec):
    """Rigid-body data of one wheelset (axle + wheels + discs)."""

    mass: Q("kg") = F(1.85e3, "wheelset mass Mw", gt=0)
    roll_inertia: Q("kg m^2") = F(9.15e2, "rigid wheelset roll moment of inertia about X", gt=0)
    yaw_inertia: Q("kg m^2") = F(9.15e2, "rigid wheelset yaw moment of inertia about Z", gt=0)
    spin_inertia: Q("kg m^2") = F(1.4e2, "wheelset spin moment of inertia about its axle", gt=0)


class SuspensionSpec(Spec):
    """Linear spring-damper element per attachment point, in X, Y and Z."""

    kx: Q("N/m") = F(..., "longitudinal stiffness per element", ge=0)
    ky: Q("N/m") = F(..., "lateral stiffness per element", ge=0)
    kz: Q("N/m") = F(..., "vertical stiffness per element", ge=0)
    cx: Q("N s/m") = F(0.0, "longitudinal damping per element", ge=0)
    cy: Q("N s/m") = F(..., "lateral damping per element", ge=0)
    cz: Q("N s/m") = F(..., "vertical damping per element", ge=0)
    semi_span: Q("m") = F(..., "lateral half distance between the left and right elements", gt=0, le=2.0)


class YawDamperSpec(Spec):
    """Anti-yaw dampers between bogie frame and car body (optional, not in Table A1)."""

    enabled: bool = F(False, "include anti-yaw dampers (one per bogie side)")
    semi_span: Q("m") = F(1.3, "lateral half distance between the two yaw dampers of a bogie", gt=0, le=2.0)
    series_stiffness: Q("N/m") = F(4.0e6, "series (joint) stiffness of each damper", gt=0)
    velocities: tuple[float, ...] = F((0.0, 0.01, 0.03, 0.2), "force-velocity curve: velocities [m/s], increasing from 0")
    forces: tuple[float, ...] = F((0.0, 13.2e3, 20.5e3, 25.75e3), "force-velocity curve: forces [N], same length")

    @model_validator(mode="after")
    def _curve(self) -> "YawDamperSpec":
        if len(self.velocities) != len(self.forces) or len(self.velocities) < 2:
            raise ValueError("velocities and forces must have the same length (at least 2)")
        if self.velocities[0] != 0.0 or any(b <= a for a, b in zip(self.velocities, self.velocities[1:])):
            raise ValueError(f"velocities must start at 0 and increase strictly, got {self.velocities}")
        if any(f < 0 for f in self.forces):
            raise ValueError(f"forces must be >= 0, got {self.forces}")
        return self


class VehicleGeometrySpec(Spec):
    """Distances that place the suspensions on the bodies."""

    half_bogie_distance: Q("m") = F(9.0, "half distance between bogie centres (lc)", gt=0, le=20)
    half_wheelbase: Q("m") = F(1.25, "half distance between the axles of a bogie (lt)", gt=0, le=3)
    wheel_radius: Q("m") = F(0.43, "nominal rolling radius r0", gt=0.2, le=0.7)
    half_rolling_circle_distance: Q("m") = F(0.7465, "half distance between the nominal rolling circles (b0)", gt=0.5, le=1.0)
    carbody_above_secondary: Q("m") = F(1.415, "height of the car body centre of gravity above the secondary suspension plane", ge=0, le=3)
    secondary_below_bogie: Q("m") = F(0.081, "depth of the secondary suspension plane below the bogie centre of gravity", ge=-1, le=1)
    bogie_above_wheelset: Q("m") = F(0.14, "height of the bogie centre of gravity above the wheelset centre", ge=-1, le=1)

    @property
    def wheelset_x(self):
        """Body-fixed X of the four wheelsets from the car centre, leading first [m]: lc + lt, lc - lt,
        -lc + lt, -lc - lt (a NumPy array)."""
        import numpy as np

        lc, lt = self.half_bogie_distance, self.half_wheelbase
        return np.array([lc + lt, lc - lt, -lc + lt, -lc - lt])

    @property
    def wheelset_span(self) -> float:
        """From the leading to the trailing wheelset, 2 (lc + lt) [m]: the car length that places the run's start
        and the curving windows."""
        return 2.0 * (self.half_bogie_distance + self.half_wheelbase)


class VehicleSpec(Spec):
    """The 35-DOF car: one car body, two bogie frames and four wheelsets."""

    carbody: BodySpec = F(..., "car body")
    bogie: BodySpec = F(..., "bogie frame (both bogies are equal)")
    wheelset: WheelsetInertiaSpec = F(WheelsetInertiaSpec(), "rigid-body data of each wheelset")
    primary: SuspensionSpec = F(..., "primary suspension, one element per axle box")
    secondary: SuspensionSpec = F(..., "secondary suspension, one element per bogie side")
    yaw_damper: YawDamperSpec = F(YawDamperSpec(), "anti-yaw dampers")
    geometry: VehicleGeometrySpec = F(VehicleGeometrySpec(), "suspension placement")
