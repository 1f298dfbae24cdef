"""Hill's truncation about a forward-flight orbit may exceed 15 harmonics (issue #17).

With the shaft tilted back the reverse flow covers more of the span and the exponents
settle slowly: case-IV-T at mu = 0.3, alpha_s = -0.1 rad changed by 3.1e-10 (over the
1e-10 asked) from H = 13 to 15, where the hub-fixed analysis used to stop with a
ConvergenceError; the coupled analysis already went to 23. The oracle is Hill's own
convergence test (the exponents of H and H - 2 within 1e-10 of max |s|), now met at
H > 15 (measured: H = 23, 9.1e-11).
"""

from __future__ import annotations

import numpy as np

from bearingless.config import load_config
from bearingless.hub_fixed import RotorModel, forward_flight_modes, solve_periodic_equilibrium
from bearingless.hub_fixed.periodic import HILL_MAX_HARMONICS


def test_slowly_settling_exponents_reach_a_truncation_beyond_15() -> None:
    cfg = load_config("case-IV-T", ["flight.advance_ratio=0.3", "flight.shaft_angle=-0.1"])
    rotor = RotorModel.from_config(cfg)
    eq = solve_periodic_equilibrium(rotor)
    modes, harmonics, change = forward_flight_modes(rotor, eq)
    assert 15 < harmonics <= HILL_MAX_HARMONICS
    assert change < 1e-10
    sigma = np.asarray(modes.sigma)
    assert np.all(np.isfinite(sigma))
