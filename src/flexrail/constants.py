"""Physical constants shared by the models (SI)."""

GRAVITY = 9.81  # [m/s^2] gravitational acceleration of every load: the static wheel loads, the cant's gravity
# components in curves and the quasi-static formulas (flexrail.curve.quasi_static). 0.03 % above standard
# gravity (9.80665 m/s^2); one value throughout, so that the balancing speed of the formulas is the model's.
