"""Ballasted track spec (docs/references.md [ZhaiWangCai2009]): rails, pads, sleepers, ballast, subgrade, modal basis.

Geometry of the rail cross-section used by the track model (Zhai's axes: Y right, Z down):
the rail's bending and torsion coordinates refer to its shear centre, which lies on the rail's
vertical symmetry axis ``shear_centre_height`` above the bottom of the foot. Pad forces act at the
bottom of the foot; wheel forces act at the top of the head, ``height`` above the bottom of the
foot. See docs/theory/track.md.
"""

from __future__ import annotations

from typing import Literal

from pydantic import model_validator

from flexrail.config.base import Spec
from flexrail.config.layout import SegmentSpec, check_layout
from flexrail.config.units import F, Q


class RailSpec(Spec):
    """Rail section and material (one rail; both rails are equal)."""

    mass_per_length: Q("kg/m") = F(60.64, "rail mass per unit length Mr", gt=0)
    young_modulus: Q("Pa") = F(2.06e11, "rail Young's modulus E", gt=0)
    shear_modulus: Q("Pa") = F(7.9e10, "rail shear modulus G", gt=0)
    area: Q("m^2") = F(7.745e-3, "cross-section area A", gt=0)
    inertia_vertical: Q("m^4") = F(3.217e-5, "second moment of area for vertical bending Iy", gt=0)
    inertia_lateral: Q("m^4") = F(5.24e-6, "second moment of area for lateral bending Iz", gt=0)
    torsion_stiffness: Q("N m^2") = F(1.96e5, "torsional stiffness GK", gt=0)
    polar_inertia: Q("m^4") = F(3.74e-5, "polar second moment of area I0 (torsional inertia rho I0 per length)", gt=0)
    shear_coefficient: float = F(0.4, "Timoshenko shear coefficient kappa for vertical bending [1]", gt=0, le=1)
    shear_coefficient_lateral: float = F(
        0.4, "Timoshenko shear coefficient kappa for lateral bending [1]", gt=0, le=1
    )
    beam_model: Literal["timoshenko", "euler_bernoulli"] = F(
        "timoshenko",
        "bending theory of the rail: 'timoshenko' (shear and rotary inertia, bending branch kept) or "
        "'euler_bernoulli' (shear rigid, no rotary inertia)",
    )
    height: Q("m") = F(0.176, "rail height, bottom of the foot to the top of the head", gt=0.05, le=0.3)
    shear_centre_height: Q("m") = F(
        0.042, "height of the shear (torsion) centre above the bottom of the foot", gt=0, le=0.3
    )
    foot_width: Q("m") = F(0.150, "width of the rail foot (pad width; gives the pad's roll stiffness)", gt=0, le=0.3)


class PadSpec(Spec):
    """Rail pad / fastener, per rail seat."""

    kv: Q("N/m") = F(4.0e7, "vertical pad stiffness KpV", gt=0)
    cv: Q("N s/m") = F(5.0e4, "vertical pad damping CpV", ge=0)
    kl: Q("N/m") = F(2.0e7, "lateral pad stiffness KpL", gt=0)
    cl: Q("N s/m") = F(5.0e4, "lateral pad damping CpL", ge=0)


class SleeperSpec(Spec):
    """Rigid sleeper with vertical, lateral and roll DOF."""

    mass: Q("kg") = F(349.0, "sleeper mass Ms", gt=0)
    spacing: Q("m") = F(0.6, "sleeper spacing Ls", gt=0.2, le=1.5)
    length: Q("m") = F(2.6, "sleeper length", gt=1.5, le=3.5)
    roll_inertia: Q("kg m^2") = F(197.0, "sleeper roll moment of inertia about its centre", gt=0)
    lateral_stiffness: Q("N/m") = F(5.0e7, "sleeper-ballast lateral stiffness", gt=0)
    lateral_damping: Q("N s/m") = F(4.0e4, "sleeper-ballast lateral damping", ge=0)
    rail_seat_half_spacing: Q("m") = F(
        0.7525, "lateral distance from the track centre line to each rail seat (rail centre line)", gt=0.3, le=1.2
    )


class BallastSpec(Spec):
    """Equivalent ballast mass under each rail seat, shear coupling and subgrade."""

    mass: Q("kg") = F(466.0, "ballast equivalent mass per rail seat Mb", gt=0)
    kv: Q("N/m") = F(8.0e7, "sleeper-ballast vertical stiffness Kbv (per rail seat)", gt=0)
    cv: Q("N s/m") = F(1.0e5, "sleeper-ballast vertical damping Cbv (per rail seat)", ge=0)
    shear_stiffness: Q("N/m") = F(
        7.8e7, "shear stiffness Kw between longitudinally neighbouring ballast masses (same rail side)", ge=0
    )
    shear_damping: Q("N s/m") = F(
        8.0e4, "shear damping Cw between longitudinally neighbouring ballast masses (same rail side)", ge=0
    )
    cross_shear_stiffness: Q("N/m") = F(
        0.0, "shear stiffness between the left and right ballast masses under one sleeper", ge=0
    )
    cross_shear_damping: Q("N s/m") = F(
        0.0, "shear damping between the left and right ballast masses under one sleeper", ge=0
    )
    subgrade_stiffness: Q("N/m") = F(6.5e7, "ballast-subgrade stiffness Kfv", gt=0)
    subgrade_damping: Q("N s/m") = F(3.1e4, "ballast-subgrade damping Cfv", ge=0)


class TrackSpec(Spec):
    """The three-layer ballasted track and its modal basis (a cyclic track, see docs/theory/track.md)."""

    rail: RailSpec = F(RailSpec(), "rail section and material")
    pad: PadSpec = F(PadSpec(), "rail pads")
    sleeper: SleeperSpec = F(SleeperSpec(), "sleepers")
    ballast: BallastSpec = F(BallastSpec(), "ballast and subgrade")
    window_length: Q("m") = F(
        60.0,
        "least length of the cyclic (ring) track; the ring holds the least whole number of sleepers that covers it",
        gt=5, le=2000,
    )
    cutoff_frequency: Q("Hz") = F(
        2500.0, "highest vertical bending mode frequency kept in the rail basis", gt=100, le=20000
    )
    cutoff_frequency_lateral: Q("Hz") = F(
        1500.0, "highest lateral bending and torsion mode frequency kept in the rail basis (1.5 kHz keeps dt = 1e-4 s stable with the lateral creep force on the rail head)", gt=100, le=20000
    )
    left_out_modes: Literal["coupled", "point"] = F(
        "coupled",
        "the rail modes left out of the basis, quasi-static: 'coupled' at every force point (wheels and pads: "
        "the sleeper-passing force converged with the default basis); 'point' only under each wheel's own load, "
        "in series with the contact (the kernel R(0), no couplings between force points; docs/theory/track.md)",
    )
    layout: tuple[SegmentSpec, ...] = F(
        (),
        "track alignment: [[track.layout]] tables with kind = straight, transition or curve, in the direction of "
        "travel from s = 0 (empty = straight track); the bodies and the track follow it in curvilinear "
        "coordinates (docs/theory/curves.md)",
    )

    def modal_json(self) -> str:
        """The JSON of everything the track model (modes, tables) depends on: the spec without ``layout``."""
        return self.model_dump_json(exclude={"layout"})

    @model_validator(mode="after")
    def _layout(self) -> "TrackSpec":
        check_layout(self.layout)
        return self
