"""Wheel-rail contact: profiles, contact geometry (direct and tabulated), Hertz, Kalker; creep laws
Kalker linear, SHE, FASTSIM and Polach.

Conventions (Zhai): X forward, Y lateral to the right, Z vertical down; roll positive when the
right side goes down. SI units throughout (mm only in profile files and CLI output labels).
See docs/theory/contact.md for the equations and sign conventions.

The names are imported lazily (``flexrail._lazy``): the geometry pulls in xarray and the conicity
``scipy.integrate``, which a run that only needs the contact table does not.
"""

from flexrail._lazy import attach as _attach

_MODULES = {  # module: the public names it defines
    "conicity": (
        "equivalent_conicity",
    ),
    "creep": (
        "CREEP_FASTSIM", "CREEP_KALKER_LINEAR", "CREEP_MODELS", "CREEP_POLACH", "CREEP_SHE", "FASTSIM_NX",
        "FASTSIM_NY", "creep_forces", "creepages", "fastsim", "fastsim_flexibilities", "polach",
        "she_factor",
    ),
    "geometry": (
        "F_ANGLE", "F_ANGLE_WHEEL", "F_CURV_A", "F_CURV_B", "F_GAP", "F_RADIUS", "F_RHO_Y", "F_RHO_Z",
        "F_X_LEAD", "F_Y_RAIL", "F_Y_WHEEL", "NFIELDS", "NO_CONTACT_GAP", "WheelRailGeometry",
        "contact_points", "place_pair", "solve_wheel_contact",
    ),
    "hertz": (
        "TREAD_CONICAL", "TREAD_WORN", "hertz_coefficients", "hertz_constant", "hertz_constant_zhai",
        "hertz_normal_force", "hertz_semi_axes",
    ),
    "kalker": (
        "kalker_coefficients", "kalker_table",
    ),
    "profiles": (
        "Profile", "builtin_names", "get_rail_profile", "get_wheel_profile",
    ),
    "table": (
        "ContactTable", "build_contact_table", "pair_from_spec", "wheel_contact",
    ),
    "wheelset_geometry": (
        "default_flange_back_spacing", "geometry_functions", "wheelset_pose",
    ),
}
_NAMES = {name: module for module, names in _MODULES.items() for name in names}
__getattr__, __dir__ = _attach(__name__, {k: f"flexrail.contact.{v}" for k, v in _NAMES.items()},
                               submodules=("arcs", "chn60", "conicity", "creep", "geometry", "hertz", "kalker", "lma", "measured",
                                           "profiles", "rail_60e1", "s1002", "table", "tables", "wheelset_geometry"))

__all__ = sorted(_NAMES)
