r"""Tests of the forward-flight flap oracle (``tests/oracles_forward_flight.py``) itself.

The oracle is what the forward-flight analysis of issue #17 will be tested against, so it
is checked here against what does not share its code: closed forms written out below,
adaptive quadrature of the strip integrals, Liouville's formula, a second integrator
(fixed-step RK4 with Richardson extrapolation), Hill's method on the same periodic
coefficients, and the classical hinge-limit coefficients and trim of Johnson,
*Helicopter Theory* (1980), chapter 5.

**High advance ratio.** Issue #17 and the task brief quote the classical result (Peters
and Hohenemser 1971; Johnson ch. 12) that the flap motion of a blade without a spring
becomes unstable near mu = 1.8-2.3 depending on gamma and on the reverse-flow
treatment. We could not retrieve a copy of either text to verify the printed numbers, so
no published boundary is asserted: the test locates the oracle's boundary and checks it
for self-consistency (a real multiplier crossing the unit circle there, the second
integrator agreeing on both sides). The values it finds (e = 0, full span, Johnson's
reverse flow) are mu = 2.339 (gamma 4), 2.228 (gamma 8) and 2.362 (gamma 12), inside the
quoted range; the forward-flow expression everywhere ("none") gives mu = 1.39-1.41.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad
from scipy.optimize import brentq

from oracles_forward_flight import (
    REVERSE_FLOW,
    FlapBlade,
    FlightCondition,
    classical_trim,
    flap_coefficients,
    flap_forcing,
    floquet_exponents,
    hill_exponents,
    kink_azimuths,
    lifting_integral,
    monodromy,
    monodromy_rk4,
    numerical_trim,
    periodic_response,
    response_harmonics,
    thrust_over_solidity,
)

TWO_PI = 2.0 * math.pi
#: a blade with every term: offset, spring, cutout, tip loss, chord
FULL = FlapBlade(
    lock_number=8.0,
    flap_frequency_squared=1.1,
    hinge_offset=0.05,
    root_cutout=0.15,
    tip_loss=0.97,
    chord=0.06,
)
#: gamma 14 near the hover frequency 1/2 (mod 1): in forward flight the multipliers lock
#: onto the negative real axis; the cutout keeps reverse flow off the span up to mu = 0.3
LOCKING = FlapBlade(lock_number=14.0, root_cutout=0.3)


def _multipliers_close(s1: np.ndarray, s2: np.ndarray, atol: float) -> float:
    """Return the largest distance between the multipliers of two exponent sets, best matched."""
    m1, m2 = np.exp(TWO_PI * s1), np.exp(TWO_PI * s2)
    return float(min(np.abs(m1 - m2).max(), np.abs(m1 - m2[::-1]).max()))


# ---------------------------------------------------------------- the strip integrals


@pytest.mark.parametrize("treatment", list(REVERSE_FLOW))
@pytest.mark.parametrize("mu", [0.0, 0.3, 1.2, 2.5])
def test_lifting_integral_against_quadrature(treatment: str, mu: float) -> None:
    blade = FlapBlade(
        lock_number=6.0, hinge_offset=0.04, root_cutout=0.12, tip_loss=0.97, reverse_flow=treatment
    )
    e, (x0, B) = blade.hinge_offset, blade.span
    w = {"none": lambda u: 1.0, "exclude": lambda u: float(u > 0), "johnson": np.sign}[treatment]
    for psi in np.linspace(0.1, TWO_PI - 0.1, 11):
        d = mu * math.sin(psi)
        split = min(max(-d, x0), B)
        for p, q in [(2, 1), (1, 1), (1, 2), (2, 2)]:

            def f(x: float, d: float = d, p: int = p, q: int = q) -> float:
                return float(w(x + d) * (x - e) ** p * (x + d) ** q)

            ref = (
                quad(f, x0, split, epsabs=1e-15, epsrel=1e-13)[0]
                + quad(f, split, B, epsabs=1e-15, epsrel=1e-13)[0]
            )
            # closed-form polynomial vs adaptive quadrature: round-off of sums of O(1) terms
            assert_allclose(
                lifting_integral(blade, mu, psi, p, q),
                ref,
                rtol=1e-12,
                atol=1e-14,
                err_msg=f"p={p}, q={q}, psi={psi:.3f}",
            )


@pytest.mark.parametrize("mu", [0.1, 0.35, 0.8])
def test_hinge_limit_coefficients_are_the_classical_ones(mu: float) -> None:
    """Johnson ch. 5: C = g/8 (1 + 4/3 mu sin), K = 1 + g/8 (4/3 mu cos + mu^2 sin 2psi)."""
    g = 7.0
    psi = np.linspace(0.0, TWO_PI, 37)
    C, K = flap_coefficients(FlapBlade(lock_number=g), mu, psi)
    assert_allclose(C, g / 8 * (1 + 4 / 3 * mu * np.sin(psi)), rtol=1e-14, atol=1e-15)
    assert_allclose(
        K, 1 + g / 8 * (4 / 3 * mu * np.cos(psi) + mu**2 * np.sin(2 * psi)), rtol=1e-14, atol=1e-15
    )
    flight = FlightCondition(
        mu, inflow_ratio=0.03, collective=0.1, twist=-0.08, cyclic_cos=0.02, cyclic_sin=-0.05
    )
    s, c = np.sin(psi), np.cos(psi)
    theta = 0.1 + 0.02 * c - 0.05 * s
    F = (
        g
        / 8
        * (
            theta * (1 + 8 / 3 * mu * s + 2 * mu**2 * s**2)
            - 0.08 * (4 / 5 + 2 * mu * s + 4 / 3 * mu**2 * s**2)
            - 0.03 * (4 / 3 + 2 * mu * s)
        )
    )
    assert_allclose(flap_forcing(FlapBlade(lock_number=g), flight, psi), F, rtol=1e-13, atol=1e-15)


def test_reverse_flow_treatments_agree_off_the_span() -> None:
    """With x0 > mu the flow is never reversed on the lifting span: the three are one model."""
    out = [
        floquet_exponents(
            monodromy(FlapBlade(lock_number=8.0, root_cutout=0.5, reverse_flow=t), 0.45)
        )
        for t in REVERSE_FLOW
    ]
    assert_allclose(out[1], out[0], atol=1e-14)
    assert_allclose(out[2], out[0], atol=1e-14)
    assert (
        kink_azimuths(FlapBlade(lock_number=8.0, root_cutout=0.5, reverse_flow="exclude"), 0.45)
        == []
    )


# ---------------------------------------------------------------- Floquet exponents


@pytest.mark.parametrize(
    "blade",
    [FULL, FlapBlade(lock_number=5.0), FlapBlade.uniform(12.0, hinge_offset=0.1, spring=0.3)],
    ids=["full", "hinge", "offset-spring"],
)
def test_hover_exponents_are_the_constant_coefficient_roots(blade: FlapBlade) -> None:
    r"""Hover, mu = 0: s^2 + C0 s + K0 = 0, s = -C0/2 +- i sqrt(K0 - C0^2/4), C0 and K0 written out.

    With u = x - e over [x0 - e, B - e]: C0 = (g/2) [u^4/4 + e u^3/3],
    K0 = nu^2 - (g/2)(c/2) [u^3/3 + e u^2/2] (u_T = x, no cyclic flow in hover).
    """
    g, e, c = blade.lock_number, blade.hinge_offset, blade.chord
    a, b = blade.span[0] - e, blade.span[1] - e
    C0 = g / 2 * ((b**4 - a**4) / 4 + e * (b**3 - a**3) / 3)
    K0 = blade.flap_frequency_squared - g / 2 * c / 2 * ((b**3 - a**3) / 3 + e * (b**2 - a**2) / 2)
    s = np.roots([1.0, C0, K0]).astype(complex)
    got = floquet_exponents(monodromy(blade, 0.0))
    # DOP853 at rtol 1e-11 over one period: 1e-10 on multipliers of modulus < 1
    assert _multipliers_close(got, s, 1e-10) < 1e-10
    assert_allclose(got.real, s.real, atol=1e-9)


@pytest.mark.parametrize("mu", [0.1, 0.2, 0.3, 0.4, 0.5])
@pytest.mark.parametrize(
    "blade", [FULL, LOCKING, FlapBlade(lock_number=6.0)], ids=["full", "locking", "hinge"]
)
def test_hill_method_agrees_with_the_transition_matrix(blade: FlapBlade, mu: float) -> None:
    """Hill's method (30 harmonics) on the same coefficients, smooth for reverse_flow='none'."""
    got = floquet_exponents(monodromy(blade, mu))
    hill = hill_exponents(blade, mu, harmonics=30)
    # both methods converge to round-off on smooth coefficients; 1e-8 of the exponents
    assert _multipliers_close(got, hill, 1e-8) < 1e-9
    assert_allclose(np.sort(got.real), np.sort(hill.real), atol=1e-8 * np.abs(got).max())


@pytest.mark.parametrize("treatment", ["exclude", "johnson"])
@pytest.mark.parametrize("mu", [0.6, 1.5, 2.5])
def test_transition_matrix_against_rk4_with_richardson(treatment: str, mu: float) -> None:
    """Reverse flow on the span (kinked coefficients): a second integrator, the same pieces."""
    blade = FlapBlade(lock_number=8.0, root_cutout=0.1, reverse_flow=treatment)
    # RK4 h = pi/200 per piece, extrapolated: O(h^6) ~ 1e-11 on O(1) entries
    assert_allclose(monodromy_rk4(blade, mu, 100), monodromy(blade, mu), atol=2e-9)


@pytest.mark.parametrize("treatment", list(REVERSE_FLOW))
@pytest.mark.parametrize("mu", [0.3, 1.0, 2.0])
def test_liouville_sum_of_exponents(treatment: str, mu: float) -> None:
    """Liouville: det Phi = exp(-int C dpsi), the exponents sum to minus the mean damping."""
    blade = FlapBlade(lock_number=9.0, hinge_offset=0.03, chord=0.05, reverse_flow=treatment)
    pts = kink_azimuths(blade, mu)
    mean_C = (
        quad(
            lambda p: float(flap_coefficients(blade, mu, p)[0]),
            0.0,
            TWO_PI,
            points=pts or None,
            epsabs=1e-14,
            epsrel=1e-13,
            limit=200,
        )[0]
        / TWO_PI
    )
    s = floquet_exponents(monodromy(blade, mu))
    assert_allclose(s.sum().real, -mean_C, atol=1e-9)


@pytest.mark.parametrize("mu", [0.2, 0.3])
def test_locked_multipliers_split_the_damping(mu: float) -> None:
    """Real negative multipliers: both exponents at Im s = 1/2, real parts different, sum -C-bar."""
    s = floquet_exponents(monodromy(LOCKING, mu))
    assert_allclose(s.imag, [0.5, 0.5], atol=1e-12)
    assert s[1].real - s[0].real > 0.2
    hill = hill_exponents(LOCKING, mu, harmonics=30)
    assert_allclose(hill.real, s.real, atol=1e-8)
    # hover: a complex pair with equal real parts (the split is forward flight's)
    s0 = floquet_exponents(monodromy(LOCKING, 0.0))
    assert_allclose(s0[0].real, s0[1].real, atol=1e-10)
    assert abs(s0[0].imag) < 0.5


@pytest.mark.slow
@pytest.mark.parametrize("gamma", [4.0, 8.0, 12.0])
def test_high_advance_ratio_flap_instability_is_consistent(gamma: float) -> None:
    """Johnson's reverse flow, no spring, e = 0: the boundary (not verified against print)."""
    blade = FlapBlade(lock_number=gamma, reverse_flow="johnson")

    def growth(mu: float) -> float:
        return float(floquet_exponents(monodromy(blade, mu)).real.max())

    assert growth(1.5) < 0.0 < growth(3.0)
    mu_c = brentq(growth, 1.5, 3.0, xtol=1e-9)
    multipliers = np.linalg.eigvals(monodromy(blade, mu_c))
    k = np.argmax(np.abs(multipliers))
    assert_allclose(abs(multipliers[k]), 1.0, atol=1e-7)
    assert abs(multipliers[k].imag) < 1e-9, "the flap instability is of the real-multiplier type"
    for mu, sign in ((mu_c - 0.02, -1.0), (mu_c + 0.02, 1.0)):
        rk = np.abs(np.linalg.eigvals(monodromy_rk4(blade, mu, 100))).max()
        assert math.copysign(1.0, math.log(rk)) == sign
    assert 1.8 < mu_c < 2.5, f"mu_c = {mu_c:.4f} (the range quoted by issue #17, unverified)"


# ---------------------------------------------------------------- trim closed forms


@pytest.mark.parametrize("mu", [0.1, 0.25, 0.4])
def test_classical_trim_zeroes_the_first_harmonic_balance(mu: float) -> None:
    """With beta = beta_0 the flap equation's mean, cos and sin projections vanish exactly."""
    g, lam, t0, tw = 8.0, 0.04, 0.15, -0.1
    t1c, t1s, beta0 = classical_trim(mu, lam, t0, tw, g)
    blade = FlapBlade(lock_number=g)
    psi = TWO_PI * np.arange(64) / 64
    _, K = flap_coefficients(blade, mu, psi)
    F = flap_forcing(blade, FlightCondition(mu, lam, t0, tw, t1c, t1s), psi)
    r = K * beta0 - F  # beta' = beta'' = 0
    # trapezoid, exact for these trigonometric polynomials (degree 3): round-off
    assert_allclose([r.mean(), (r * np.cos(psi)).mean(), (r * np.sin(psi)).mean()], 0.0, atol=1e-15)


@pytest.mark.slow
def test_classical_trim_against_the_exact_periodic_response() -> None:
    """The exact response's higher harmonics shift the trim at O(mu^3): the observed order."""
    g, lam, t0, tw = 8.0, 0.04, 0.15, -0.1
    blade = FlapBlade(lock_number=g)
    errors = []
    mus = [0.05, 0.1, 0.2]
    for mu in mus:
        flight = FlightCondition(mu, lam, t0, tw)
        t1c, t1s = numerical_trim(blade, flight)
        psi, beta = periodic_response(blade, FlightCondition(mu, lam, t0, tw, t1c, t1s))
        h = response_harmonics(psi, beta)
        # the exact trim zeroes the exact first harmonic: integration error only
        assert_allclose(h[1:], 0.0, atol=1e-10)
        c1c, c1s, _ = classical_trim(mu, lam, t0, tw, g)
        errors.append(math.hypot(t1c - c1c, t1s - c1s))
    order = np.polyfit(np.log(mus), np.log(errors), 1)[0]
    assert 2.7 < order < 3.3, f"observed order {order:.2f} of the classical trim's error"
    assert errors[0] < 2e-6


@pytest.mark.parametrize("mu", [0.1, 0.3])
def test_linear_inflow_forcing_by_quadrature(mu: float) -> None:
    """The linear inflow's flap forcing against the integral by adaptive quadrature.

    ``-(gamma/2) int w (x - e) u_T x (lambda_c cos psi + lambda_s sin psi) dx`` with the
    Johnson reverse-flow sign, to 1e-12.
    """
    blade = FlapBlade(lock_number=8.0, hinge_offset=0.05, reverse_flow="johnson")
    lc, ls = 0.03, -0.02
    uniform = FlightCondition(mu, 0.04, 0.1)
    linear = FlightCondition(mu, 0.04, 0.1, inflow_cos=lc, inflow_sin=ls)
    x0, B = blade.span
    e = blade.hinge_offset
    for psi in np.linspace(0.0, TWO_PI, 7, endpoint=False):
        got = flap_forcing(blade, linear, psi) - flap_forcing(blade, uniform, psi)

        def integrand(x: float, psi: float = psi) -> float:
            ut = x + mu * math.sin(psi)
            return float(np.sign(ut) * (x - e) * ut * x)

        split = min(max(-mu * math.sin(psi), x0), B)
        value = quad(integrand, x0, split)[0] + quad(integrand, split, B)[0]
        expected = -0.5 * blade.lock_number * (lc * math.cos(psi) + ls * math.sin(psi)) * value
        assert abs(got - expected) <= 1e-12 * max(abs(expected), 1e-3)


def test_linear_inflow_flapping_in_hover_is_the_closed_form() -> None:
    """At mu = 0 (e = 0, nu = 1, full span) the inflow lambda_c x cos psi gives beta_1s = -lambda_c.

    The forcing is -(gamma/8) lambda_c cos psi, at resonance with the damping gamma/8:
    beta = -lambda_c sin psi. Likewise lambda_s x sin psi gives beta_1c = +lambda_s.
    """
    blade = FlapBlade(lock_number=8.0)
    for lc, ls in ((0.02, 0.0), (0.0, 0.015)):
        flight = FlightCondition(0.0, 0.0, 0.0, inflow_cos=lc, inflow_sin=ls)
        psi, beta = periodic_response(blade, flight)
        _, b1c, b1s = response_harmonics(psi, beta)
        assert_allclose([b1c, b1s], [ls, -lc], atol=1e-9)


@pytest.mark.parametrize("mu", [0.0, 0.2, 0.45])
def test_thrust_closed_form_by_quadrature(mu: float) -> None:
    """C_T/(sigma a) = (1/2) mean int (u_T^2 theta - u_P u_T) dx, any first-harmonic flapping."""
    lam, t0, tw, t1c, t1s = 0.05, 0.12, -0.14, 0.03, -0.06
    b0, b1c, b1s = 0.05, -0.02, 0.015  # the flapping cancels from the mean thrust
    x, wx = np.polynomial.legendre.leggauss(6)
    x, wx = 0.5 * (x + 1.0), 0.5 * wx  # exact on [0, 1] for degree <= 11
    psi = TWO_PI * np.arange(32) / 32  # exact for trigonometric degree <= 15
    X, P = np.meshgrid(x, psi, indexing="ij")
    ut = X + mu * np.sin(P)
    beta = b0 + b1c * np.cos(P) + b1s * np.sin(P)
    dbeta = -b1c * np.sin(P) + b1s * np.cos(P)
    up = lam + X * dbeta + mu * beta * np.cos(P)
    theta = t0 + tw * X + t1c * np.cos(P) + t1s * np.sin(P)
    ct_sa = 0.5 * (wx @ (ut**2 * theta - up * ut)).mean()
    assert_allclose(thrust_over_solidity(1.0, mu, lam, t0, tw, t1s), ct_sa, rtol=1e-13)
    assert_allclose(thrust_over_solidity(5.7, mu, lam, t0, tw, t1s), 5.7 * ct_sa, rtol=1e-13)
