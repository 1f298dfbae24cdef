"""The nonlinear simulation of the hub-fixed blade in forward flight (issue #17).

Oracles:
* the periodic equilibrium (harmonic balance, bearingless.hub_fixed.periodic) against the
  simulator: started on the orbit without disturbance, the simulated motion stays on the
  harmonic-balance orbit to the orbit's own truncation error;
* the Floquet exponent of the lag mode (Hill's method about the orbit) against the
  damping identified from the simulated disturbance (the response minus the orbit), to
  the bounds of the hover checks (tests/simulate/test_simulate.py, docs/validation.md:
  2 % or 0.005 1/s on sigma, 0.5 % on omega);
* mu -> 0: at advance ratio 0 the hover path is taken untouched, and the forward-flight
  path about the periodic equilibrium of mu = 0 reproduces the hover simulation.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from bearingless.analysis import analyze
from bearingless.cli import main
from bearingless.config import load_config
from bearingless.errors import BearinglessError, ConfigError
from bearingless.hub_fixed import RotorModel, solve_periodic_equilibrium
from bearingless.simulate import (
    identify,
    jacobi_integral,
    mode_disturbance,
    rate_disturbance,
    simulate,
    simulation_model,
)

# As the hover checks (test_simulate.py): 1e-3 rad, rtol 1e-5, 6 revolutions.
AMPLITUDE = 1e-3
RTOL = 1e-5
REVOLUTIONS = 6


def _flight(mu: float) -> list[str]:
    return [f"flight.advance_ratio={mu}"]


def _weights(model) -> np.ndarray:
    """Return the weights of the harmonic change: 1/l for translations, 1 for angles."""
    length = model.rotor.flexbeam.length
    return np.array([1.0 / length] * 3 + [1.0] * 3)


@pytest.mark.parametrize("distribution", ["uniform", "drees"])
def test_simulation_started_on_the_orbit_stays_on_it(distribution: str) -> None:
    """Three revolutions from the orbit at psi = 0 without disturbance, mu = 0.1.

    The harmonic-balance orbit is exact up to its truncation: the harmonics change by
    ``harmonic_change`` from ``H - 2`` to ``H`` (4.1e-9 here, spectral convergence: the
    reverse flow stays off the lifting span at mu = 0.1), and the error of ``H`` is
    below that change. The simulated motion (the exact nonlinear equations, the same
    hub motion, control c(psi) and inflow) must then stay within ``harmonic_change`` of
    the orbit, translations over the flexbeam length, angles in rad. Measured 1.1e-10.
    The integrator's share is ``rtol`` times the unit of an undisturbed start, 1e-6:
    1e-11. The check discriminates: the orbit's 1/rev flap and lag are 1e5 times the
    bound, so any error in the hub motion, the cyclic or the orbit's phase shows. With
    Drees' inflow (``aero.inflow_distribution``) the simulator must fly the orbit's
    inflow distribution too (its lateral cyclic is 4 times the uniform one's).
    """
    cfg = load_config("nominal", [*_flight(0.1), f'aero.inflow_distribution="{distribution}"'])
    model = simulation_model(cfg)
    flight = model.flight
    assert flight is not None
    H = flight.harmonic_count
    bound = flight.harmonic_change
    assert H >= 4
    assert bound < 1e-6, f"mu = 0.1: the orbit's harmonics changed by {bound:.2e}"
    sim = simulate(model, rate_disturbance(model, {}), 3, rtol=RTOL)
    departure = np.abs(sim.perturbation()[:, 0]) * _weights(model)
    first_harmonic = np.hypot(flight.harmonics()[1], flight.harmonics()[2]) * _weights(model)
    assert first_harmonic[4] > 1e4 * bound  # flap 1/rev, the motion being checked
    assert departure.max() <= bound, (
        f"simulated motion left the orbit (H = {H}) by {departure.max():.2e} > the "
        f"orbit's truncation estimate {bound:.2e}"
    )


@pytest.mark.slow
@pytest.mark.parametrize("mu", [0.1, 0.2, 0.3])
def test_lag_floquet_exponent_matches_the_simulation(mu: float) -> None:
    """The identified damping of the disturbed orbit against the Floquet exponent.

    Issue #17's oracle at mu = 0.3, with the bounds of the hover checks: 2 % or 0.005
    1/s on sigma, 0.5 % on omega (the frequency of the dominant rotating-frame
    harmonic). The start is the whole Floquet solution at psi = 0 (the eigenvector of
    the monodromy matrix about the orbit, all harmonics), so that the record holds the
    lag mode alone. Measured (rtol 1e-5, 6 revolutions, 1e-3 rad): mu = 0.1 sigma
    0.45378 against 0.45364 1/s (0.03 %), mu = 0.2 0.38320 against 0.38263 (0.15 %),
    mu = 0.3 0.24372 against 0.24422 (0.20 %); from the dominant harmonic alone mu =
    0.3 gave 0.2536 against 0.2451 (3.5 %, before the case-I pitch rate entered the
    kinematics). Leaving out the first revolutions shortens the record of
    the per-sample fit: 1, 2, 3 skipped give 0.2442, 0.2596, 0.1761 at mu = 0.3.
    The simulation at mu = 0.3 takes 30 s.
    """
    cfg = load_config("nominal", _flight(mu))
    result = analyze(cfg)
    assert result.method == "floquet"
    mode = result.modes[result.modes.labels.index("lag")]
    model = simulation_model(cfg, result.equilibrium, flight=result.flight)
    start = mode_disturbance(model, result.modes, "lag", AMPLITUDE)
    ident = identify(simulate(model, start, REVOLUTIONS, rtol=RTOL))
    d_sigma = max(0.02 * abs(mode.sigma), 0.005)
    assert abs(ident.sigma - mode.sigma) <= d_sigma, (
        f"mu = {mu}: simulated sigma {ident.sigma:.6g} vs Floquet {mode.sigma:.6g} 1/s"
    )
    assert abs(ident.omega - mode.omega) <= 0.005 * mode.omega


def test_hover_path_is_untouched_at_zero_advance_ratio() -> None:
    """At mu = 0 there is no periodic equilibrium: the hover model as before."""
    model = simulation_model(load_config("nominal"))
    assert model.flight is None
    q, qd, qdd = model.orbit(np.array([0.0, 1.0]))
    assert np.array_equal(q, np.tile(model.equilibrium.q, (2, 1)))
    assert not qd.any()
    assert not qdd.any()


def test_forward_flight_path_at_mu_zero_reproduces_the_hover_simulation() -> None:
    """The forward-flight path (flight_hub, c(psi), the orbit) about the mu = 0 orbit.

    Both integrate the same equations from the same start (the lag mode at 1e-3 rad) in
    departures from states that differ by the equilibrium solvers' tolerance (the
    hover Newton and the harmonic balance at mu = 0, whose harmonics vanish): the
    histories agree to the integrator's error, rtol x amplitude = 1e-8 rad per step,
    accumulated over two revolutions; bound 1e-7 rad, angles and translations over
    the flexbeam length (measured below 1e-9), and the identified sigma to 1e-6 1/s.
    """
    cfg = load_config("nominal")
    result = analyze(cfg)
    hover = simulation_model(cfg, result.equilibrium)
    orbit = solve_periodic_equilibrium(RotorModel.from_config(cfg), start=result.equilibrium)
    assert np.max(np.abs(orbit.harmonics()[1:])) < 1e-10
    forward = dataclasses.replace(hover, flight=orbit)
    start = mode_disturbance(hover, result.modes, "lag", AMPLITUDE)
    a = simulate(hover, start, 2, rtol=RTOL)
    b = simulate(forward, start, 2, rtol=RTOL)
    w = _weights(hover)
    difference = np.abs(a.perturbation() - b.perturbation())[:, 0] * w
    assert difference.max() <= 1e-7
    assert identify(a).sigma == pytest.approx(identify(b).sigma, abs=1e-6)


def test_air_resonance_in_forward_flight_is_a_config_error(capsys) -> None:
    cfg = load_config("air-resonance-IIA", _flight(0.1))
    with pytest.raises(ConfigError, match=r"flight\.advance_ratio = 0\.1 .*analysis\.case"):
        simulation_model(cfg)
    code = main(["simulate", "air-resonance-IIA", "--set", "flight.advance_ratio=0.1",
                 "--disturb", "lag"])  # fmt: skip
    err = capsys.readouterr().err
    assert code == 2
    assert "analysis.case = 'air_resonance'" in err
    assert "Traceback" not in err


def test_cli_prints_the_identified_sigma_next_to_the_floquet_exponent(capsys) -> None:
    code = main(["simulate", "nominal", "--set", "flight.advance_ratio=0.1", "--disturb",
                 "lag", "--revolutions", "3", "--rtol", "1e-4"])  # fmt: skip
    out = capsys.readouterr().out
    assert code == 0
    assert "Floquet exponent" in out
    assert "lag (floquet)" in out
    assert "simulation" in out


def test_jacobi_integral_refuses_forward_flight() -> None:
    """In forward flight the hub's motion and c(psi) do work: no Jacobi integral.

    The hover simulation of the same configuration is accepted (the refusal is the
    flight's, not the hub-fixed blade's), and the message names the key and its value.
    """
    hover = simulation_model(load_config("nominal"))
    sim = simulate(hover, rate_disturbance(hover, {"zeta": 1e-3}), 0.05, rtol=RTOL)
    assert np.isfinite(jacobi_integral(sim)).all()
    model = simulation_model(load_config("nominal", _flight(0.1)))
    sim = simulate(model, rate_disturbance(model, {"zeta": 1e-3}), 0.05, rtol=RTOL)
    with pytest.raises(BearinglessError, match=r"flight\.advance_ratio = 0\.1: hover only"):
        jacobi_integral(sim)
