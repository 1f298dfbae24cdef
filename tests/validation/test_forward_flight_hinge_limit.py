r"""Forward flight of the hub-fixed blade in the hinge limit, against the flap oracle (#17).

Oracle: ``tests/oracles_forward_flight.py`` (no bearingless import): the rigid
offset-hinged, spring-restrained blade with the periodic coefficients of strip theory
(Peters and Hohenemser, JAHS 16(2), 1971; Johnson, *Helicopter Theory*, 1980, ch. 5 and
12), its transition matrix by DOP853 and principal-log exponents; the reverse-flow lift
``"johnson"`` (:math:`L \propto |u_T|(u_T\theta - u_P)`), which is the airloads' own
(``docs/theory.md`` 16.5), and the three-quarter-chord term ``-(c/2)\Omega\beta``
(``chord = c/R``).

Full model: the nominal blade on a flexbeam of length ``l`` at hub radius ``e`` with
stiffnesses ``K l`` held as ``l -> 0`` (flap ``K_beta``, lag ``1e7`` and torsion ``1e5``
N m/rad, ``EA/l = 1e10`` N/m: lag near 5/rev, torsion and axial far above the flap), the
``"lift"`` airloads with the aerodynamic centre on the pitch axis, no drag, moment or
gravity, a fixed inflow 0, zero pitch and fixed cyclic 0: the equilibrium is the
undeformed blade (to the centrifugal stretch) and the flap equation with periodic
coefficients is the exact linearization's flap part, the lag, torsion and stretch
decoupled from it at this equilibrium. ``gamma`` and ``nu_beta^2 = 1 + e m x_g/I_beta +
K_beta/(I_beta Omega^2)`` are read from the configuration at ``R = e + L`` (the limit).

Tolerance. The hinge limit is first order in ``l`` (hinge position, tension
stiffening), so the exponent is ``s(l) = s0 + c1 l + c2 l^2``: the observed order
``log2(|s(l) - s0|/|s(l/2) - s0|)`` must be within 0.1 of 1 (measured 0.99-1.00) and the
Richardson extrapolant ``2 s(l/2) - s(l)`` within 1e-4 per rev of the oracle's (measured
1.4e-6 to 2.3e-5 per rev; the rest is the Gauss quadrature of the lift across the
reverse-flow boundary, which grows with mu). The first-order errors at ``l = 5 mm`` are
3e-4 to 1.8e-3 per rev, above the tolerance, so that a wrong limit fails.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from bearingless.config import Config, load_config
from bearingless.hub_fixed import RotorModel, forward_flight_modes, solve_periodic_equilibrium
from oracles_forward_flight import (
    FlapBlade,
    FlightCondition,
    classical_trim,
    floquet_exponents,
    monodromy,
    numerical_trim,
)

LENGTHS = (0.01, 0.005)  # flexbeam lengths l [m]; the second is half the first
EXPONENT_TOL = 1e-4  # per rev, on a Richardson-extrapolated Floquet exponent
BLADE_LENGTH, FLAP_INERTIA, MASS, MASS_CENTER = 4.4, 193.6, 30.0, 2.2  # the nominal blade
CHORD, LIFT_SLOPE = 0.27, 5.7


@dataclass(frozen=True)
class Case:
    """One hinge-limit blade and advance ratio."""

    advance_ratio: float
    hub_radius: float  #: e [m]
    flap_spring: float  #: K_beta [N m/rad]
    lock_number: float | None = None  #: gamma (the air density set by it), None: 1.225
    root_cutout: float | None = None  #: x0 as a fraction of R, None: the hinge


CASES = {
    # e = 0.3 m (e/R = 0.064): reverse flow on the lifting span above mu = 0.064
    "offset_mu0.1": Case(0.1, 0.3, 6.0e4),
    "offset_mu0.3": Case(0.3, 0.3, 6.0e4),
    "offset_mu0.5": Case(0.5, 0.3, 6.0e4),
    # gamma 14 near the hover frequency 1/2 (mod 1), no offset: the multipliers lock onto
    # the negative real axis (the two exponents' damping split); cutout 0.3 R
    "locked_mu0.2": Case(0.2, 0.0, 1.0e3, lock_number=14.0, root_cutout=0.3),
    "locked_mu0.3": Case(0.3, 0.0, 1.0e3, lock_number=14.0, root_cutout=0.3),
}


def _radius(case: Case) -> float:
    return case.hub_radius + BLADE_LENGTH


def _config(case: Case, length: float) -> Config:
    R = _radius(case)
    rho = 1.225
    if case.lock_number is not None:
        rho = case.lock_number * FLAP_INERTIA / (LIFT_SLOPE * CHORD * R**4)
    cutout = 0.0 if case.root_cutout is None else case.root_cutout * R - case.hub_radius
    return load_config(
        "nominal",
        [
            f"flexbeam.length={length}",
            f"flexbeam.flap_stiffness={case.flap_spring * length}",
            f"flexbeam.lag_stiffness={1e7 * length}",
            f"flexbeam.torsion_stiffness={1e5 * length}",
            f"flexbeam.axial_stiffness={1e10 * length}",
            f"rotor.hub_radius={case.hub_radius}",
            "aero.airloads=lift",
            "aero.inflow=0.0",
            "aero.drag_coefficient=0.0",
            "aero.moment_coefficient=0.0",
            f"aero.air_density={rho}",
            f"aero.root_cutout={cutout}",
            "aero.tip_loss=1.0",
            "analysis.gravity=0.0",
            "analysis.pitch=0.0",
            "control.system=none",
            f"flight.advance_ratio={case.advance_ratio}",
            "flight.trim=fixed",
        ],
    )


def _oracle(case: Case) -> np.ndarray:
    """Return the oracle's exponents [per rev], from the configuration's numbers at R = e + L."""
    cfg = _config(case, LENGTHS[0])
    R, Omega = _radius(case), cfg.rotor_speed
    bl = cfg.blade
    gamma = cfg.aero.air_density * cfg.aero.lift_slope * bl.chord * R**4 / bl.flap_inertia
    nu2 = (
        1.0
        + case.hub_radius * bl.mass * bl.mass_center / bl.flap_inertia
        + case.flap_spring / (bl.flap_inertia * Omega**2)
    )
    blade = FlapBlade(
        lock_number=gamma,
        flap_frequency_squared=nu2,
        hinge_offset=case.hub_radius / R,
        root_cutout=case.root_cutout,
        chord=bl.chord / R,
        reverse_flow="johnson",
    )
    return floquet_exponents(monodromy(blade, case.advance_ratio))


def _nearest(model: np.ndarray, s: complex) -> complex:
    """Return the model exponent nearest ``s`` modulo i (per rev: the same multiplier)."""
    d = model - s
    d = d.real + 1j * (np.mod(d.imag + 0.5, 1.0) - 0.5)
    return complex(s + d[np.argmin(np.abs(d))])


def _model(case: Case, length: float, oracle: np.ndarray) -> np.ndarray:
    rotor = RotorModel.from_config(_config(case, length))
    modes, _, _ = forward_flight_modes(rotor, solve_periodic_equilibrium(rotor))
    s = modes.eigenvalues / rotor.blade.rotor_speed
    both = np.concatenate([s, s.conj()])  # a pair is reported once
    return np.array([_nearest(both, x) for x in oracle])


@pytest.mark.parametrize("name", list(CASES))
def test_flap_floquet_exponents_reach_the_oracle_in_the_hinge_limit(name: str) -> None:
    """Exponents of the full model -> the oracle's, linearly in l (module docstring)."""
    case = CASES[name]
    expected = _oracle(case)
    s1, s2 = (_model(case, length, expected) for length in LENGTHS)
    e1, e2 = np.abs(s1 - expected).max(), np.abs(s2 - expected).max()
    extrapolated = 2.0 * s2 - s1
    detail = (
        f"{name}: oracle {np.round(expected, 6)}, model {np.round(s2, 6)} (l = 5 mm), "
        f"errors {e1:.2e} {e2:.2e}, extrapolated {np.abs(extrapolated - expected).max():.2e}"
    )
    assert abs(math.log2(e1 / e2) - 1.0) < 0.1, detail
    assert np.abs(extrapolated - expected).max() < EXPONENT_TOL, detail
    if case.lock_number is not None:
        # locked: both at Im s = 1/2 per rev, the damping split (Peters & Hohenemser)
        np.testing.assert_allclose(expected.imag, 0.5, atol=1e-12, err_msg=detail)
        assert abs(s2[0].real - s2[1].real) > 0.2, detail


#: a soft flap spring (nu_beta^2 - 1 = 0.0026), no offset, a chord of 2.7 mm and the
#: Lock number kept by the air density; cutout 0.25 R: no reverse flow on the span
TRIM_LAMBDA, TRIM_PITCH, TRIM_CUTOUT = 0.04, 0.15, 0.25
FLAP_TOL = 1e-4  # rad, on the extrapolated first-harmonic flapping (docstring below)


def _trim_config(
    length: float,
    mu: float,
    cyclic: tuple[float, float],
    amplitude: float = 1.0,
    distribution: str = "uniform",
) -> Config:
    """Return the hinge-limit blade of the trim tests; ``amplitude`` scales pitch, inflow."""
    R = length + BLADE_LENGTH
    return load_config(
        "nominal",
        [
            f"flexbeam.length={length}",
            f"flexbeam.flap_stiffness={1e3 * length}",
            f"flexbeam.lag_stiffness={1e7 * length}",
            f"flexbeam.torsion_stiffness={1e5 * length}",
            f"flexbeam.axial_stiffness={1e10 * length}",
            "rotor.hub_radius=0.0",
            "blade.chord=0.0027",
            "blade.pitch_inertia=1e-6",
            "aero.air_density=122.5",
            "aero.airloads=lift",
            f"aero.inflow={amplitude * TRIM_LAMBDA}",
            "aero.drag_coefficient=0.0",
            f"aero.root_cutout={TRIM_CUTOUT * R - length}",
            "aero.tip_loss=1.0",
            "analysis.gravity=0.0",
            f"analysis.pitch={amplitude * TRIM_PITCH}",
            "control.system=none",
            f"flight.advance_ratio={mu}",
            "flight.trim=fixed",
            f"flight.cyclic=[{cyclic[0]!r}, {cyclic[1]!r}]",
            f'aero.inflow_distribution="{distribution}"',
        ],
    )


def _drees(mu: float, lam: float) -> tuple[float, float]:
    """Return Drees' ``(k_x, k_y)`` (Johnson, *Helicopter Theory*, 4.1.3), written out here."""
    chi = math.atan(mu / lam)
    return 4.0 / 3.0 * (1.0 - math.cos(chi) - 1.8 * mu**2) / math.sin(chi), -2.0 * mu


def _flapping_of_the_oracle_trim(
    mu: float, amplitude: float = 1.0, distribution: str = "uniform", oracle_inflow: str = ""
) -> tuple[np.ndarray, np.ndarray]:
    """Fly the oracle's cyclic of zero flapping; return it and the model's 1/rev flap.

    The flap ``(beta_1c, beta_1s)`` is extrapolated to ``l = 0`` from ``LENGTHS``. The
    oracle's inflow is the model's (``distribution``) unless ``oracle_inflow`` names
    another.
    """
    lam = amplitude * TRIM_LAMBDA
    kx, ky = _drees(mu, lam) if (oracle_inflow or distribution) == "drees" else (0.0, 0.0)
    results = []
    for length in LENGTHS:
        cfg = _trim_config(length, mu, (0.0, 0.0), amplitude, distribution)
        nu2 = 1.0 + 1e3 / (cfg.blade.flap_inertia * cfg.rotor_speed**2)
        blade = FlapBlade(
            lock_number=cfg.lock_number,
            flap_frequency_squared=nu2,
            chord=cfg.blade.chord / cfg.radius,
            root_cutout=TRIM_CUTOUT,
            reverse_flow="johnson",
        )
        flight = FlightCondition(
            mu, lam, amplitude * TRIM_PITCH, inflow_cos=kx * lam, inflow_sin=ky * lam
        )
        exact = numerical_trim(blade, flight)
        rotor = RotorModel.from_config(_trim_config(length, mu, exact, amplitude, distribution))
        eq = solve_periodic_equilibrium(rotor)
        results.append(eq.harmonics()[1:3, 4])  # beta_1c, beta_1s
        if amplitude == 1.0 and kx == 0.0:
            classical = classical_trim(mu, TRIM_LAMBDA, TRIM_PITCH, 0.0, cfg.lock_number)[:2]
            # the closed form and the exact trim: O(mu^3) apart (cutout: x0^3 more)
            assert np.abs(np.subtract(classical, exact)).max() < 0.05 * abs(exact[1])
    return np.asarray(exact), 2.0 * results[1] - results[0]


@pytest.mark.parametrize("mu", [0.1, 0.2])
def test_cyclic_of_zero_flapping_in_the_hinge_limit(mu: float) -> None:
    r"""The oracle's cyclic of zero first-harmonic flapping gives the model zero flapping.

    The cyclic is the oracle's exact one (:func:`numerical_trim`, the periodic response
    with the same cutout, chord and soft spring), which the classical closed form
    (:func:`classical_trim`, Johnson ch. 5) approaches at O(mu^3) (the oracle's own test:
    order 3). Flying that cyclic, the model's first-harmonic flap, extrapolated to
    ``l = 0``, is below 1e-4 rad: measured 5.0e-5 rad at mu = 0.1 and 7.8e-5 rad at
    mu = 0.2 (0.13 % of theta_1s), the oracle's small-angle error
    (:func:`test_trim_remainder_is_second_order_in_the_amplitude`). The tolerance fails a
    cyclic off by the classical closed form's own O(mu^3) error at mu = 0.2, and it
    failed the model before the blade's pitch rate in case I entered its kinematics
    (1.0e-4 rad at mu = 0.2, a remainder first order in the amplitude: the oracle's
    ``(c/2) theta'`` term).
    """
    _, flap = _flapping_of_the_oracle_trim(mu)
    assert np.abs(flap).max() < FLAP_TOL, f"mu = {mu}: beta_1c, beta_1s {flap}"


@pytest.mark.parametrize("mu", [0.1, 0.3])
def test_trim_remainder_is_second_order_in_the_amplitude(mu: float) -> None:
    r"""What remains of the flapping is the oracle's small-angle error, second order.

    The oracle is the flap equation linearized in every angle (flap, pitch, inflow
    angle); the model is geometrically exact. Scaling the collective and the inflow
    by ``a`` scales the oracle's cyclic by ``a`` and leaves its flapping zero; the
    model's flapping relative to the cyclic must then fall like ``a^2`` (terms such as
    ``beta_0^2``, ``phi^2``). Halving ``a`` twice from 1: ratios 4.1, 4.1 (mu = 0.1) and
    4.5, 4.4 (mu = 0.3), accepted in [3.3, 5]; a mismatch first order in the angles
    (a missing or wrong linear term of the flap equation, such as the ``(c/2) theta'``
    of the blade's pitch rate before it was in the kinematics: ratios 2.4 and 1.5) gives
    ratios falling to 1.
    """
    relative = []
    for amplitude in (1.0, 0.5, 0.25):
        cyclic, flap = _flapping_of_the_oracle_trim(mu, amplitude)
        relative.append(float(np.abs(flap).max() / np.abs(cyclic).max()))
    ratios = [relative[0] / relative[1], relative[1] / relative[2]]
    assert all(3.3 < r < 5.0 for r in ratios), f"mu = {mu}: {relative}, ratios {ratios}"


DREES_TOL = 2.5e-5  # rad, first-harmonic flap at a quarter of the trim amplitude


@pytest.mark.parametrize("mu", [0.1, 0.2])
def test_cyclic_of_zero_flapping_with_drees_inflow(mu: float) -> None:
    r"""Drees' linear inflow (``aero.inflow_distribution = "drees"``) against the oracle's.

    The oracle's flap forcing with the linear inflow
    :math:`\lambda + x\lambda(k_x\cos\psi + k_y\sin\psi)` (``FlightCondition.inflow_cos``,
    ``inflow_sin``; its own closed-form check in ``test_forward_flight_oracle.py``), with
    Drees' coefficients written out in the test (:func:`_drees`). The inflow gradient
    needs a lateral cyclic several times larger (theta_1c 0.049 against 0.010 rad at
    mu = 0.2), so the small-angle remainder of the uniform case is larger too: at full
    amplitude 5.4e-4 rad, second order (relative 7.2e-3, 1.9e-3, 4.8e-4 at amplitudes 1,
    1/2, 1/4: ratios 3.8, 4.0). At a quarter of the amplitude the model's flap is below
    2.5e-5 rad (measured 9.5e-6 and 9.2e-6 rad at mu = 0.1, 0.2) and the halving ratio
    from 1/2 is in [3.3, 5] (4.2, 4.0); the oracle's uniform-inflow cyclic there leaves
    the model flapping by the inflow's effect (1.2e-2 rad at both, 470 times the
    tolerance): the distribution is applied, with the oracle's sign and size.
    """
    cyclic_half, half = _flapping_of_the_oracle_trim(mu, 0.5, distribution="drees")
    cyclic, flap = _flapping_of_the_oracle_trim(mu, 0.25, distribution="drees")
    assert np.abs(flap).max() < DREES_TOL, f"mu = {mu}: beta_1c, beta_1s {flap}"
    ratio = (np.abs(half).max() / np.abs(cyclic_half).max()) / (
        np.abs(flap).max() / np.abs(cyclic).max()
    )
    assert 3.3 < ratio < 5.0, f"mu = {mu}: ratio {ratio}"
    _, wrong = _flapping_of_the_oracle_trim(mu, 0.25, distribution="drees", oracle_inflow="uniform")
    assert np.abs(wrong).max() > 20 * DREES_TOL, f"mu = {mu}: {wrong}"
