r"""Forward-flight flap oracle: a rigid, offset-hinged, spring-restrained blade, periodic airloads.

Tests-only module (import as ``from oracles_forward_flight import ...``, as
``tests/oracles_pitch_flap.py``). Pure numpy/scipy: nothing here calls bearingless. It is
the independent reference that the forward-flight Floquet analysis and trim of issue #17
are tested against.

**Sources.** The flap equation with periodic coefficients is the classical one of
D. A. Peters and K. H. Hohenemser, "Application of the Floquet transition matrix to
problems of lifting rotor stability", Journal of the American Helicopter Society 16(2),
1971, and of W. Johnson, *Helicopter Theory*, Princeton University Press, 1980 (Dover
1994), chapter 5 (rotary-wing aerodynamics in forward flight: the flap equation and its
harmonic solution) and chapter 12 (flap stability in forward flight); the same in
W. Johnson, *Rotorcraft Aeromechanics*, Cambridge University Press, 2013. No copy of
those texts could be retrieved when this oracle was written: the equations below were
**derived here** from strip theory in the form of those chapters, and the classical
hinge-limit special cases (``e = 0``, ``x0 = 0``, ``B = 1``, ``c = 0``) reproduce the
coefficients as they are usually quoted,
:math:`C = \frac{\gamma}{8}(1 + \frac43\mu\sin\psi)` and
:math:`K = 1 + \frac{\gamma}{8}(\frac43\mu\cos\psi + \mu^2\sin 2\psi)`.

**Conventions** (those of the project, ``docs/theory.md`` section 1). Azimuth
:math:`\psi = \Omega t` from the downstream direction (the body's ``n1``, aft) in the
direction of rotation; the advancing blade is at :math:`\psi = 90^\circ`. Flap
:math:`\beta` positive up, pitch :math:`\theta` positive nose up. Lengths are fractions
of the radius R, time is :math:`\psi` (rates ``' = d/d psi``), velocities are in units of
:math:`\Omega R`. The inflow ratio :math:`\lambda` is the total flow *down* through the
hub (shaft) plane, uniform: :math:`\lambda = \mu\tan\alpha_s + \lambda_i`, the shaft angle
:math:`\alpha_s` positive with the disk tilted forward, the advance ratio
:math:`\mu = V\cos\alpha_s/(\Omega R)`. Pitch
:math:`\theta = \theta_0 + \theta_{tw}x + \theta_{1c}\cos\psi + \theta_{1s}\sin\psi`, with
:math:`\theta_0` the collective at the shaft axis (Johnson's convention, not the
project's 0.75 R reference: :math:`\theta_{.75} = \theta_0 + 0.75\theta_{tw}`).

**Blade.** Rigid, hinged at ``e`` (fraction of R), flap inertia :math:`I_\beta` about the
hinge, Lock number :math:`\gamma = \rho a c R^4/I_\beta`, rotating flap frequency
:math:`\nu_\beta^2 = 1 + e S_\beta R/I_\beta + K_\beta/(I_\beta\Omega^2)` (the centrifugal
stiffening of the offset, :math:`S_\beta` the first moment about the hinge, and the hinge
spring; a uniform blade has :math:`eS_\beta R/I_\beta = \frac32 e/(1-e)`). The lifting span
is :math:`x_0 \le x \le B` (root cutout :math:`x_0 \ge e`, tip-loss factor ``B``).

**Section velocities** (the section at radius ``x``, in the flapped blade's axes, to
first order in :math:`\beta`):

.. math::

    u_T = x + \mu\sin\psi, \qquad
    u_P = \lambda + (x - e)\beta' + \mu\beta\cos\psi - \frac{c}{2}(\beta + \theta'),

:math:`u_T` from the leading edge, :math:`u_P` down through the section. :math:`\mu\beta
\cos\psi` is the radial free stream turned into the normal by the flap. The last term is
the note of issue #17: the flapped span axis carries the component :math:`\Omega
\sin\beta` of the shaft rotation, so the section turns nose up about its own span at
:math:`\Omega\sin\beta + \dot\theta`, and the three-quarter-chord point, ``c/2`` behind
the pitch axis (the aerodynamic centre, the quarter chord, taken on the pitch axis),
moves along the section normal at :math:`-(c/2)(\Omega\beta + \dot\theta)`, lowering the
normal air velocity seen there; the angle of attack is taken at that point (the
project's airloads, ``docs/theory.md`` section 7). ``chord = 0`` drops it.

**Lift** (quasi-steady strip theory, lift slope ``a``, no drag, no stall, small angles):
:math:`L = \frac12\rho a c(\Omega R)^2\, w(u_T)\,(u_T^2\theta - u_T u_P)` per span, the
flap moment about the hinge :math:`\int (x - e) L\,dx` over the lifting span. The factor
``w`` is the **reverse-flow treatment** (``FlapBlade.reverse_flow``), where
:math:`u_T < 0` (retreating side, :math:`x < -\mu\sin\psi`):

* ``"none"``: :math:`w = 1`, the forward-flow expression everywhere (the classical
  closed forms, which ignore reverse flow);
* ``"exclude"``: :math:`w = H(u_T)`, no lift where the flow is reversed;
* ``"johnson"``: :math:`w = \mathrm{sign}(u_T)`, i.e. :math:`L \propto |u_T|(u_T\theta -
  u_P)`: the normal force of a thin section in a wind from the trailing edge
  (:math:`|W|` times the wind's component normal to the chord), the reverse-flow lift of
  Johnson's chapter 5.

With ``x0 >= mu`` (or ``x0 >= mu`` over the span of interest) there is no reverse flow on
the lifting span and the three agree.

**Flap equation.** Dividing the hinge moment balance by :math:`I_\beta\Omega^2`,

.. math::

    \beta'' + C(\psi)\beta' + K(\psi)\beta = F(\psi),

    C = \frac{\gamma}{2}\int w\,(x-e)^2 u_T\,dx, \qquad
    K = \nu_\beta^2 + \frac{\gamma}{2}\int w\,(x-e)\,u_T
        \Bigl(\mu\cos\psi - \frac{c}{2}\Bigr)dx,

    F = \frac{\gamma}{2}\int w\,(x-e)\Bigl[u_T^2\theta - u_T\lambda
        + u_T\frac{c}{2}\theta'\Bigr]dx,

all integrals over :math:`[x_0, B]`. With :math:`u = x - e` and :math:`d = e + \mu\sin
\psi` (so that :math:`u_T = u + d`) each is a sum of the exact polynomial integrals
:math:`\int u^p (u + d)^q du = \sum_k \binom{q}{k} d^{q-k} u^{p+k+1}/(p+k+1)`, split at
the reverse-flow boundary :math:`u = -d` when it lies on the span
(:func:`lifting_integral`): the coefficients are closed forms in :math:`\mu\sin\psi`,
piecewise where the reverse-flow region meets the span.

**Floquet exponents** (:func:`monodromy`, :func:`floquet_exponents`). The transition
matrix of :math:`y = (\beta, \beta')` over one period :math:`T = 2\pi` by DOP853 (rtol
1e-11), integrated piecewise between the azimuths where the reverse-flow boundary crosses
the ends of the span (the coefficients' kinks); the exponents
:math:`s = \ln\Lambda/(2\pi)` [per rev, units of :math:`\Omega`] with the **principal
logarithm**: :math:`-\frac12 < \mathrm{Im}\,s \le \frac12`. A complex pair of
multipliers gives :math:`s = -\sigma \pm i\omega`, :math:`0 < \omega < \frac12`; when the
multipliers lock onto the real axis both exponents have the same imaginary part, ``0``
(positive multipliers) or ``1/2`` (negative), and different real parts (the damping
split), their sum staying :math:`-\bar C` (Liouville: :math:`\det\Phi =
\exp(-\int_0^{2\pi} C\,d\psi)`). The true frequency is :math:`\omega + k` for an integer
``k`` that the exponent cannot tell; compare exponents modulo ``i`` (or the multipliers).
Two independent checks: a fixed-step RK4 with Richardson extrapolation
(:func:`monodromy_rk4`) and Hill's method on the same coefficients (:func:`hill_exponents`).

**Trim closed forms** (:func:`classical_trim`, :func:`thrust_over_solidity`): the hinge
limit with zero offset, no spring (:math:`\nu_\beta = 1`), full span, ``c = 0``, no
reverse-flow treatment, flap truncated to its first harmonic :math:`\beta = \beta_0 +
\beta_{1c}\cos\psi + \beta_{1s}\sin\psi` relative to the hub plane (Johnson chapter 5,
rederived here by projecting the flap equation on 1, cos, sin):

.. math::

    \beta_0 = \frac{\gamma}{8}\Bigl[\theta_0(1 + \mu^2) + \frac45\theta_{tw}
              (1 + \frac56\mu^2) + \frac43\mu\theta_{1s} - \frac43\lambda\Bigr],

    \beta_{1s}(1 + \tfrac12\mu^2) + \tfrac43\mu\beta_0 = \theta_{1c}(1 + \tfrac12\mu^2),

    -\beta_{1c}(1 - \tfrac12\mu^2) = \theta_{1s}(1 + \tfrac32\mu^2)
        + \mu\bigl(\tfrac83\theta_0 + 2\theta_{tw} - 2\lambda\bigr),

so that zero first-harmonic flapping needs
:math:`\theta_{1c} = \frac43\mu\beta_0/(1 + \frac12\mu^2)` and
:math:`\theta_{1s} = -\mu(\frac83\theta_0 + 2\theta_{tw} - 2\lambda)/(1 + \frac32\mu^2)`.
The thrust, :math:`C_T/\sigma = \frac{a}{2}[\theta_0(\frac13 + \frac12\mu^2) +
\frac14\theta_{tw}(1 + \mu^2) + \frac12\mu\theta_{1s} - \frac12\lambda]`, the
first-harmonic flapping cancelling from it. The exact periodic response has higher
harmonics (:math:`\beta_2 = O(\mu^2)`) that feed its first harmonic at
:math:`O(\mu^3)`: :func:`numerical_trim` gives the cyclic of zero first harmonic of the
exact periodic response, which differs from the closed form at that order.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.integrate import solve_ivp

__all__ = [
    "REVERSE_FLOW",
    "FlapBlade",
    "FlightCondition",
    "classical_trim",
    "flap_coefficients",
    "flap_forcing",
    "floquet_exponents",
    "hill_exponents",
    "kink_azimuths",
    "lifting_integral",
    "monodromy",
    "monodromy_rk4",
    "numerical_trim",
    "periodic_response",
    "response_harmonics",
    "span_integral",
    "thrust_over_solidity",
]

Array = NDArray[Any]
TWO_PI = 2.0 * math.pi
#: The reverse-flow treatments and the sign of the lift where u_T < 0.
REVERSE_FLOW: dict[str, float] = {"none": 1.0, "exclude": 0.0, "johnson": -1.0}
RTOL = 1e-11
ATOL = 1e-13


@dataclass(frozen=True)
class FlapBlade:
    """A rigid flapping blade: Lock number, frequency, offsets, lifting span, airloads.

    ``lock_number`` gamma; ``flap_frequency_squared`` nu_beta^2 [/rev^2];
    ``hinge_offset`` e/R; ``root_cutout`` x0 (``None``: the hinge); ``tip_loss`` B;
    ``chord`` c/R (the three-quarter-chord term); ``reverse_flow`` one of
    :data:`REVERSE_FLOW`.
    """

    lock_number: float
    flap_frequency_squared: float = 1.0
    hinge_offset: float = 0.0
    root_cutout: float | None = None
    tip_loss: float = 1.0
    chord: float = 0.0
    reverse_flow: str = "none"

    def __post_init__(self) -> None:
        if self.reverse_flow not in REVERSE_FLOW:
            raise ValueError(f"reverse_flow = {self.reverse_flow!r}: one of {list(REVERSE_FLOW)}")
        if not self.hinge_offset <= self.span[0] < self.span[1]:
            raise ValueError(
                f"lifting span {self.span} must start at or after e = {self.hinge_offset}"
            )

    @classmethod
    def uniform(
        cls, lock_number: float, hinge_offset: float = 0.0, spring: float = 0.0, **kwargs: Any
    ) -> FlapBlade:
        r"""Return a uniform blade from the hinge to the tip.

        Parameters
        ----------
        lock_number
            gamma [-].
        hinge_offset
            e/R [-].
        spring
            :math:`K_\beta/(I_\beta\Omega^2)` [-].
        **kwargs
            The other fields.

        Returns
        -------
        FlapBlade
            :math:`\nu_\beta^2 = 1 + \frac32 e/(1-e) + K_\beta/(I_\beta\Omega^2)`.
        """
        nu2 = 1.0 + 1.5 * hinge_offset / (1.0 - hinge_offset) + spring
        return cls(
            lock_number=lock_number, flap_frequency_squared=nu2, hinge_offset=hinge_offset, **kwargs
        )

    @property
    def span(self) -> tuple[float, float]:
        """The lifting span ``(x0, B)`` [-]."""
        x0 = self.hinge_offset if self.root_cutout is None else self.root_cutout
        return (x0, self.tip_loss)


@dataclass(frozen=True)
class FlightCondition:
    r"""Advance ratio mu, inflow ratio lambda (down), collective at the shaft, twist, cyclic.

    ``inflow_cos``, ``inflow_sin``: a linear inflow :math:`\lambda + x(\lambda_c\cos\psi +
    \lambda_s\sin\psi)` (Drees' with :math:`\lambda_c = k_x\lambda_i`,
    :math:`\lambda_s = k_y\lambda_i`), ``x = r/R``.
    """

    advance_ratio: float
    inflow_ratio: float = 0.0
    collective: float = 0.0
    twist: float = 0.0
    cyclic_cos: float = 0.0
    cyclic_sin: float = 0.0
    inflow_cos: float = 0.0
    inflow_sin: float = 0.0


def span_integral(p: int, q: int, d: Array | float, a: Array | float, b: Array | float) -> Array:
    r"""Return :math:`\int_a^b u^p (u + d)^q\,du`, exactly (a polynomial).

    Parameters
    ----------
    p, q
        Non-negative integer powers.
    d
        The shift [-], any shape broadcasting with ``a`` and ``b``.
    a, b
        The bounds [-].

    Returns
    -------
    ndarray
        :math:`\sum_{k=0}^{q}\binom{q}{k} d^{q-k}(b^{p+k+1} - a^{p+k+1})/(p+k+1)`.
    """
    d, a, b = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (d, a, b)))
    out = np.zeros(d.shape)
    for k in range(q + 1):
        n = p + k + 1
        out = out + math.comb(q, k) * d ** (q - k) * (b**n - a**n) / n
    return out


def lifting_integral(
    blade: FlapBlade, advance_ratio: float, psi: Array | float, p: int, q: int
) -> Array:
    r"""Return :math:`\int_{x_0}^{B} w(u_T)\,(x - e)^p u_T^q\,dx` at azimuths ``psi``.

    Parameters
    ----------
    blade
        The blade (span, offset, reverse-flow treatment ``w``).
    advance_ratio
        mu [-].
    psi
        Azimuths [rad].
    p, q
        Powers of the moment arm and of the tangential velocity.

    Returns
    -------
    ndarray
        The integral, split at the reverse-flow boundary ``x = -mu sin(psi)``.
    """
    e = blade.hinge_offset
    x0, B = blade.span
    d = e + advance_ratio * np.sin(np.asarray(psi, dtype=float))
    a, b = x0 - e, B - e
    split = np.clip(-d, a, b)  # u_T = u + d < 0 below it
    forward = span_integral(p, q, d, split, b)
    reverse = span_integral(p, q, d, a, split)
    return forward + REVERSE_FLOW[blade.reverse_flow] * reverse


def flap_coefficients(
    blade: FlapBlade, advance_ratio: float, psi: Array | float
) -> tuple[Array, Array]:
    """Return the periodic damping ``C(psi)`` and stiffness ``K(psi)`` of the flap equation.

    Parameters
    ----------
    blade
        The blade.
    advance_ratio
        mu [-].
    psi
        Azimuths [rad].

    Returns
    -------
    C, K
        [/rev] and [/rev^2], the shape of ``psi`` (module docstring).
    """
    g = 0.5 * blade.lock_number
    mu, c = advance_ratio, blade.chord
    C = g * lifting_integral(blade, mu, psi, 2, 1)
    I11 = lifting_integral(blade, mu, psi, 1, 1)
    K = blade.flap_frequency_squared + g * I11 * (mu * np.cos(psi) - 0.5 * c)
    return C, K


def flap_forcing(blade: FlapBlade, flight: FlightCondition, psi: Array | float) -> Array:
    r"""Return the flap forcing ``F(psi)`` of the pitch and inflow [/rev^2].

    Parameters
    ----------
    blade
        The blade.
    flight
        The flight condition and controls.
    psi
        Azimuths [rad].

    Returns
    -------
    ndarray
        :math:`\frac{\gamma}{2}\int w(x-e)[u_T^2\theta - u_T\lambda + u_T\frac c2\theta']dx`,
        with :math:`x = (x - e) + e` for the twist term and for the linear inflow
        :math:`\lambda = \lambda_0 + x(\lambda_c\cos\psi + \lambda_s\sin\psi)`.
    """
    psi = np.asarray(psi, dtype=float)
    mu, e = flight.advance_ratio, blade.hinge_offset
    theta_c = flight.collective + flight.cyclic_cos * np.cos(psi) + flight.cyclic_sin * np.sin(psi)
    theta_rate = -flight.cyclic_cos * np.sin(psi) + flight.cyclic_sin * np.cos(psi)
    I12 = lifting_integral(blade, mu, psi, 1, 2)
    I22 = lifting_integral(blade, mu, psi, 2, 2)
    I11 = lifting_integral(blade, mu, psi, 1, 1)
    pitch = (theta_c + flight.twist * e) * I12 + flight.twist * I22
    gradient = flight.inflow_cos * np.cos(psi) + flight.inflow_sin * np.sin(psi)
    linear = gradient * (lifting_integral(blade, mu, psi, 2, 1) + e * I11)
    return (
        0.5
        * blade.lock_number
        * (pitch + (0.5 * blade.chord * theta_rate - flight.inflow_ratio) * I11 - linear)
    )


def kink_azimuths(blade: FlapBlade, advance_ratio: float) -> list[float]:
    """Return the azimuths in (0, 2 pi) where the coefficients are not smooth.

    Parameters
    ----------
    blade
        The blade.
    advance_ratio
        mu [-].

    Returns
    -------
    list of float
        Sorted azimuths [rad] where the reverse-flow boundary ``x = -mu sin(psi)`` crosses
        an end of the lifting span (none for ``reverse_flow = "none"``).
    """
    if blade.reverse_flow == "none" or advance_ratio == 0.0:
        return []
    out = []
    for end in blade.span:
        if end < advance_ratio:  # mu sin(psi) = -end has roots on the retreating side
            a = math.asin(end / advance_ratio)
            out += [math.pi + a, TWO_PI - a]
    return sorted({p for p in out if 0.0 < p < TWO_PI})


def _rhs(blade: FlapBlade, flight: FlightCondition, forced: bool):  # type: ignore[no-untyped-def]
    """Return ``f(psi, y)`` of the transition matrix (and the forced response)."""

    def f(psi: float, y: Array) -> Array:
        C, K = flap_coefficients(blade, flight.advance_ratio, psi)
        Phi = y[:4].reshape(2, 2)
        dPhi = np.array([Phi[1], -K * Phi[0] - C * Phi[1]])
        if not forced:
            return dPhi.ravel()
        F = flap_forcing(blade, flight, psi)
        dz = [y[5], F - K * y[4] - C * y[5]]
        return np.concatenate([dPhi.ravel(), dz])

    return f


def _integrate(
    blade: FlapBlade, flight: FlightCondition, y0: Array, forced: bool, t_eval: Array | None = None
) -> tuple[Array, Array | None]:
    """Integrate over one period, piecewise between the kinks; return the end state and samples."""
    breaks = [0.0, *kink_azimuths(blade, flight.advance_ratio), TWO_PI]
    f = _rhs(blade, flight, forced)
    y = np.asarray(y0, dtype=float)
    samples = []
    for lo, hi in itertools.pairwise(breaks):
        sol = solve_ivp(
            f, (lo, hi), y, method="DOP853", rtol=RTOL, atol=ATOL, dense_output=t_eval is not None
        )
        if not sol.success:
            raise RuntimeError(f"oracle integration failed: {sol.message}")
        if t_eval is not None:
            te = t_eval[(t_eval >= lo) & (t_eval < hi)]
            if te.size:
                samples.append(sol.sol(te))
        y = sol.y[:, -1]
    return y, (np.concatenate(samples, axis=1) if samples else None)


def monodromy(blade: FlapBlade, advance_ratio: float) -> Array:
    """Return the transition matrix of ``(beta, beta')`` over one revolution.

    Parameters
    ----------
    blade
        The blade.
    advance_ratio
        mu [-].

    Returns
    -------
    ndarray, shape (2, 2)
        Phi(2 pi, 0) by DOP853, rtol 1e-11, piecewise between the kinks.
    """
    flight = FlightCondition(advance_ratio=advance_ratio)
    y, _ = _integrate(blade, flight, np.eye(2).ravel(), forced=False)
    return y.reshape(2, 2)


def monodromy_rk4(blade: FlapBlade, advance_ratio: float, steps: int) -> Array:
    """Return the transition matrix by fixed-step RK4 with one Richardson extrapolation.

    Parameters
    ----------
    blade
        The blade.
    advance_ratio
        mu [-].
    steps
        Steps per smooth piece (between kinks) of the coarse grid; the fine grid halves them.

    Returns
    -------
    ndarray, shape (2, 2)
        ``(16 Phi_h/2 - Phi_h)/15``: the fourth-order error removed.
    """
    breaks = [0.0, *kink_azimuths(blade, advance_ratio), TWO_PI]

    def A(psi: float) -> Array:
        C, K = flap_coefficients(blade, advance_ratio, psi)
        return np.array([[0.0, 1.0], [-float(K), -float(C)]])

    def run(n: int) -> Array:
        Phi = np.eye(2)
        for lo, hi in itertools.pairwise(breaks):
            h = (hi - lo) / n
            for i in range(n):
                t = lo + i * h
                k1 = A(t) @ Phi
                k2 = A(t + h / 2) @ (Phi + h / 2 * k1)
                k3 = A(t + h / 2) @ (Phi + h / 2 * k2)
                k4 = A(t + h) @ (Phi + h * k3)
                Phi = Phi + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        return Phi

    coarse, fine = run(steps), run(2 * steps)
    out: Array = (16.0 * fine - coarse) / 15.0
    return out


def floquet_exponents(Phi: Array) -> Array:
    """Return the Floquet exponents of a transition matrix over one revolution.

    Parameters
    ----------
    Phi
        The transition matrix over 2 pi.

    Returns
    -------
    ndarray, complex
        ``log(multiplier) / (2 pi)`` [per rev] with the principal logarithm
        (``-1/2 < Im s <= 1/2``), sorted by real part then imaginary part.
    """
    s = np.log(np.linalg.eigvals(Phi).astype(complex)) / TWO_PI
    return np.array(sorted(s, key=lambda z: (z.real, z.imag)))


def hill_exponents(
    blade: FlapBlade, advance_ratio: float, harmonics: int = 20, samples: int = 128
) -> Array:
    r"""Return the two Floquet exponents by Hill's method on the same coefficients.

    Parameters
    ----------
    blade
        The blade (smooth coefficients: ``reverse_flow = "none"`` or no reverse flow on
        the span; otherwise the Fourier series converge slowly).
    advance_ratio
        mu [-].
    harmonics
        N: the solution :math:`y = e^{s\psi}\sum_{n=-N}^{N} y_n e^{in\psi}`.
    samples
        Azimuths of the FFT of the coefficients (exact for trigonometric polynomials of
        degree below ``samples/2``).

    Returns
    -------
    ndarray, complex
        Two eigenvalues of the Hill matrix of different families (``s + i k``), taken in
        the order of the fraction of their eigenvector's norm in ``y_0``, reduced to the
        principal range of :func:`floquet_exponents` and sorted as there.
    """
    psi = TWO_PI * np.arange(samples) / samples
    C, K = flap_coefficients(blade, advance_ratio, psi)
    Ck, Kk = np.fft.fft(C) / samples, np.fft.fft(K) / samples
    N = harmonics
    n = 2 * N + 1
    H = np.zeros((2 * n, 2 * n), complex)
    for i, hi in enumerate(range(-N, N + 1)):
        H[2 * i, 2 * i] -= 1j * hi
        H[2 * i + 1, 2 * i + 1] -= 1j * hi
        H[2 * i, 2 * i + 1] += 1.0
        for j, hj in enumerate(range(-N, N + 1)):
            k = (hi - hj) % samples
            H[2 * i + 1, 2 * j] -= Kk[k]
            H[2 * i + 1, 2 * j + 1] -= Ck[k]
    s, vecs = np.linalg.eig(H)
    centre = np.linalg.norm(vecs[2 * N : 2 * N + 2], axis=0) / np.linalg.norm(vecs, axis=0)
    picked: list[complex] = []
    for z in s[np.argsort(-centre)]:
        reduced = complex(np.log(np.exp(TWO_PI * z)) / TWO_PI)
        # one member per family s + i k: the families of a real pair differ in real part only
        if all(abs(np.exp(TWO_PI * reduced) - np.exp(TWO_PI * p)) > 1e-9 for p in picked):
            picked.append(reduced)
        if len(picked) == 2:
            break
    return np.array(sorted(picked, key=lambda z: (z.real, z.imag)))


def periodic_response(
    blade: FlapBlade, flight: FlightCondition, samples: int = 64
) -> tuple[Array, Array]:
    r"""Return the periodic flap response to the pitch and inflow (shooting, exact).

    Parameters
    ----------
    blade
        The blade (its flap motion must be stable or at least have no multiplier 1).
    flight
        The flight condition and controls.
    samples
        Equally spaced azimuths over one revolution.

    Returns
    -------
    psi, beta
        Azimuths [rad] and the periodic flap angle there [rad]: the initial state
        :math:`y_0 = (I - \Phi)^{-1} y_p(2\pi)` of the periodic orbit, ``y_p`` the
        response from rest, then integrated once more.
    """
    y, _ = _integrate(blade, flight, np.concatenate([np.eye(2).ravel(), [0.0, 0.0]]), True)
    Phi = y[:4].reshape(2, 2)
    y0 = np.linalg.solve(np.eye(2) - Phi, y[4:])
    psi = TWO_PI * np.arange(samples) / samples
    _, z = _integrate(blade, flight, np.concatenate([np.eye(2).ravel(), y0]), True, t_eval=psi)
    assert z is not None
    return psi, z[4]


def response_harmonics(psi: Array, beta: Array) -> tuple[float, float, float]:
    """Return ``(beta_0, beta_1c, beta_1s)`` of periodic samples over one revolution.

    Parameters
    ----------
    psi
        Equally spaced azimuths over [0, 2 pi) [rad].
    beta
        The samples [rad].

    Returns
    -------
    tuple of float
        The mean and the first-harmonic cosine and sine amplitudes [rad] (the trapezoidal
        rule, spectrally accurate for a smooth periodic response).
    """
    return (
        float(np.mean(beta)),
        float(2.0 * np.mean(beta * np.cos(psi))),
        float(2.0 * np.mean(beta * np.sin(psi))),
    )


def numerical_trim(
    blade: FlapBlade, flight: FlightCondition, samples: int = 64
) -> tuple[float, float]:
    """Return the cyclic ``(theta_1c, theta_1s)`` of zero first-harmonic periodic flapping.

    Parameters
    ----------
    blade
        The blade.
    flight
        The flight condition; its cyclic is ignored.
    samples
        Azimuths of the harmonic analysis.

    Returns
    -------
    tuple of float
        [rad]: the response is affine in the cyclic, so three responses give it exactly.
    """

    def first(c: float, s: float) -> Array:
        _, beta = periodic_response(blade, replace(flight, cyclic_cos=c, cyclic_sin=s), samples)
        psi = TWO_PI * np.arange(samples) / samples
        return np.array(response_harmonics(psi, beta)[1:])

    h0 = first(0.0, 0.0)
    J = np.column_stack([first(1.0, 0.0) - h0, first(0.0, 1.0) - h0])
    c, s = np.linalg.solve(J, -h0)
    return float(c), float(s)


def classical_trim(
    advance_ratio: float, inflow_ratio: float, collective: float, twist: float, lock_number: float
) -> tuple[float, float, float]:
    """Return ``(theta_1c, theta_1s, beta_0)`` of zero first-harmonic flapping (hinge limit).

    Parameters
    ----------
    advance_ratio
        mu [-].
    inflow_ratio
        lambda, down through the hub plane [-].
    collective
        theta_0 at the shaft axis [rad].
    twist
        theta_tw, linear [rad per R].
    lock_number
        gamma [-].

    Returns
    -------
    tuple of float
        theta_1c, theta_1s [rad] (``theta = ... + theta_1c cos psi + theta_1s sin psi``)
        and the coning beta_0 [rad], the closed forms of the module docstring.
    """
    mu, lam = advance_ratio, inflow_ratio
    t1s = -mu * (8.0 / 3.0 * collective + 2.0 * twist - 2.0 * lam) / (1.0 + 1.5 * mu**2)
    beta0 = (
        lock_number
        / 8.0
        * (
            collective * (1.0 + mu**2)
            + 0.8 * twist * (1.0 + 5.0 / 6.0 * mu**2)
            + 4.0 / 3.0 * mu * t1s
            - 4.0 / 3.0 * lam
        )
    )
    t1c = 4.0 / 3.0 * mu * beta0 / (1.0 + 0.5 * mu**2)
    return t1c, t1s, beta0


def thrust_over_solidity(
    lift_slope: float,
    advance_ratio: float,
    inflow_ratio: float,
    collective: float,
    twist: float,
    cyclic_sin: float,
) -> float:
    """Return the classical ``C_T / sigma`` of uniform inflow, full span.

    Parameters
    ----------
    lift_slope
        a [1/rad].
    advance_ratio
        mu [-].
    inflow_ratio
        lambda, down through the hub plane [-].
    collective
        theta_0 at the shaft axis [rad].
    twist
        theta_tw [rad per R].
    cyclic_sin
        theta_1s [rad].

    Returns
    -------
    float
        ``(a/2)[theta_0 (1/3 + mu^2/2) + theta_tw (1 + mu^2)/4 + mu theta_1s/2 - lambda/2]``.
    """
    mu = advance_ratio
    return (
        0.5
        * lift_slope
        * (
            collective * (1.0 / 3.0 + 0.5 * mu**2)
            + 0.25 * twist * (1.0 + mu**2)
            + 0.5 * mu * cyclic_sin
            - 0.5 * inflow_ratio
        )
    )


def trigonometric_interpolant(
    samples: Array, frequency: float, converged: float = 1e-6, tail: int = 8
) -> Callable[[float], Array]:
    r"""Return the trigonometric polynomial through periodic samples, as a function of time.

    The transition-matrix oracles of the coupled forward-flight tests sample a periodic
    system at ``n`` (odd) equally spaced azimuths and integrate its interpolant,
    :math:`f(t) = \mathrm{Re}\sum_h w_h c_h e^{i h \Omega t}`, :math:`c` the real FFT over
    ``n``, :math:`w_0 = 1` and :math:`w_h = 2` otherwise (exact at the samples for odd
    ``n``).

    Parameters
    ----------
    samples
        Shape ``(n, ...)``: the system at the azimuths :math:`2\pi k/n`.
    frequency
        :math:`\Omega` [rad/s].
    converged
        The interpolant is required converged: the coefficients of the last ``tail``
        harmonics below ``converged`` times the largest (else AssertionError).
    tail
        How many of the last harmonics are checked.

    Returns
    -------
    callable
        ``f(t)``, of shape ``samples.shape[1:]``.
    """
    n = samples.shape[0]
    coef = np.fft.rfft(samples, axis=0) / n
    assert np.abs(coef[-tail:]).max() < converged * np.abs(coef).max()
    h = np.arange(coef.shape[0])
    w = np.where(h == 0, 1.0, 2.0)

    def f(t: float) -> Array:
        out: Array = np.tensordot(w * np.exp(1j * h * frequency * t), coef, axes=1).real
        return out

    return f
