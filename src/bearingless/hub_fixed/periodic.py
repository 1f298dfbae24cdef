r"""Forward flight of the hub-fixed blade: periodic equilibrium, trim and Floquet stability.

Issue #17, ``docs/theory.md`` section 16. The hub moves through still air at the flight
speed :math:`V = \mu\Omega R/\cos\alpha_s` with the shaft tilted forward by
:math:`\alpha_s`. In the blade's rotating hub frame at azimuth :math:`\psi` (measured
from the downstream direction in the direction of rotation, the advancing blade at
:math:`\psi = 90^\circ`) the hub velocity and gravity are (Eq. 16.1)

.. math:: v_h = \Omega R\,(-\mu\cos\psi,\; \mu\sin\psi,\; \mu\tan\alpha_s), \qquad
          g = g\,(-\sin\alpha_s\cos\psi,\; \sin\alpha_s\sin\psi,\; -\cos\alpha_s),

so that the free stream crosses the disk downward at :math:`\mu\tan\alpha_s` and the
section sees :math:`U_T \approx x\Omega R + \mu\Omega R\sin\psi`
(:func:`flight_hub`). The control input of the pitch-control system is (Eq. 16.2)

.. math:: c(\psi) = c_0 + g_c\,(\theta_{1c}\cos\psi + \theta_{1s}\sin\psi),

:math:`c_0` the collective input (the hover trim's unknown), :math:`g_c` the system's
rigid gain :math:`dc/d\theta` (1 for cases I and II, the pitch-arm radius :math:`y_1`
[m/rad] for III and IV), so that the cyclic pitch :math:`\theta_{1c}, \theta_{1s}` [rad]
turns the rigid blade and each case keeps its kinematics.

**Periodic equilibrium** (:func:`solve_periodic_equilibrium`, Eq. 16.3). The flexbeam is
quasi-static at every azimuth, as in the simulator: with the blade-side loads
:math:`L_b(q, \dot q, \ddot q, c, \lambda_i; \psi)` of :func:`bearingless.rotor.blade_loads`
and the exact flexbeam tip loads :math:`L_{fb}(q)`, the periodic motion satisfies
:math:`T^T(L_b - L_{fb}) = 0` at every :math:`\psi`. It is solved by harmonic balance in
its collocation form: ``N = 2H + 1`` equally spaced azimuths :math:`\psi_k`, the rates
:math:`\dot q = \Omega D q`, :math:`\ddot q = \Omega^2 D^2 q` with the Fourier
differentiation matrix ``D`` (exact for trigonometric polynomials of degree ``H``), and
Newton's method on the ``6N`` values with the exact Jacobian

.. math:: \frac{\partial R_k}{\partial q_j} = -K_k\,\delta_{kj} - \Omega C_k D_{kj}
          - \Omega^2 M_k (D^2)_{kj} \;(+\ \text{the change of } T^T),

assembled from the per-azimuth exact linearization (complex steps, as
:mod:`bearingless.hub_fixed.linearize`), and the columns of the control and inflow. The
unknowns are completed by the collective input (its row: the mean of
:math:`\theta_{0.75}(\psi)` equal to ``analysis.pitch``), the cyclic pitch (``flight.trim =
"zero_moment"``: the mean hub roll and pitch moments of ``b`` blades vanish, Eq. 16.4;
``"fixed"``: ``flight.cyclic``) and the induced inflow (``aero.inflow = "momentum"``:
Glauert's :math:`\lambda_i\sqrt{\mu^2 + (\mu\tan\alpha_s + \lambda_i)^2} = C_T/2` with the
mean thrust, Eq. 16.5; a number fixes it). ``H`` grows from 4 by 2 until the harmonics
change by less than :data:`HARMONIC_TOLERANCE`. In case I the blade pitch turns at the
input's rate :math:`\dot c` (``docs/theory.md`` 16.2: two more complex-step rows, the
cyclic columns through :math:`\dot c, \ddot c`). With ``aero.inflow_distribution =
"drees"`` the steady inflow is Drees' linear one (Eq. 16.6),

.. math:: \lambda(r, \psi) = \mu\tan\alpha_s + \lambda_i\Bigl(1 + k_x\frac rR\cos\psi
          + k_y\frac rR\sin\psi\Bigr), \quad k_x = \tfrac43\Bigl(\tan\frac\chi2
          - 1.8\mu\sqrt{\mu^2+\lambda^2}\Bigr), \quad k_y = -2\mu,

a function of the unknown :math:`\lambda_i` through :math:`\lambda` and the wake skew
:math:`\chi`, so that the inflow column carries it (complex steps through the analytic
:math:`\tan(\chi/2) = \mu/(\sqrt{\mu^2+\lambda^2} + |\lambda|)`).

**Floquet stability** (:func:`periodic_linearization`, :func:`forward_flight_modes`). About
the periodic orbit the perturbations obey :math:`M(\psi)\ddot x + C(\psi)\dot x +
K(\psi)x = 0`, the exact linearization at each azimuth on the trigonometric interpolant
of the orbit (control and inflow frozen, as in hover); Hill's method
(:func:`bearingless.linear.floquet_hill`) gives the Floquet exponents, each reported at the
frequency of its dominant rotating-frame harmonic, and the modes are named by the
kinetic energy of that harmonic's eigenvector, as the hover modes are.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import ConvergenceError
from ..flexbeam import FlexbeamSolution, solve_tip_pose, tip_stiffness
from ..frames import cross
from ..linear import Modes, floquet_hill
from ..rotor import (
    BLADE_DOFS,
    BLADE_MODE_LABELS,
    ROTATION,
    TRANSLATION,
    HubMotion,
    RotorModel,
    blade_loads,
    glauert_inflow,
    motion_energy,
    name_blade_modes,
)
from .equilibrium import Equilibrium, pitch_075, solve_equilibrium
from .linearize import LinearSystem
from .loading import forward_flow
from .target import Target

__all__ = [
    "HARMONIC_TOLERANCE",
    "PeriodicEquilibrium",
    "PeriodicLinearization",
    "differentiation_matrix",
    "flight_hub",
    "forward_flight_modes",
    "periodic_linearization",
    "solve_periodic_equilibrium",
]

Array = NDArray[Any]
logger = logging.getLogger(__name__)

#: Accepted change of the periodic solution when ``H`` grows by 2: tip translations over
#: the flexbeam length and angles in rad, every harmonic [-]. Where reverse flow reaches
#: the lifting span the airloads have a kink in psi (``|U_T|``), their harmonics decay
#: algebraically and alias into the collocation's low ones: the change then falls only
#: like a power of ``H`` (measured 1e-6 at H = 24 on case II at mu = 0.25), hence 1e-5
#: (``docs/theory.md`` 16.3; a dealiased, oversampled balance would do better).
HARMONIC_TOLERANCE = 1e-5
#: First and largest harmonic truncation ``H`` of the periodic equilibrium [-].
FIRST_HARMONICS, MAX_HARMONICS = 4, 24
#: Largest truncation of Hill's method about the orbit (as the coupled analysis's): with
#: reverse flow on the span the exponents settle slowly (case-IV-T at mu = 0.3 with the
#: shaft tilted back 0.1 rad: 3.1e-10 from H = 13 to 15, over the 1e-10 asked) [-]
HILL_MAX_HARMONICS = 23

_N = len(BLADE_DOFS)
_H = 1e-30  # complex step
#: azimuth samples of Hill's method (:func:`bearingless.linear.floquet_hill`) [-]
_HILL_SAMPLES = 64
#: Rows of one azimuth's complex-step batch: q (0..5), q' (6..11), q'' (12..17), the
#: control input (18) and the induced inflow (19); every row's real part is the state.
#: In case I (the input is the blade pitch, which then turns at the input's rate) two
#: more: the input's rate (20) and acceleration (21) (``_Problem.rows``).
_ROWS = 3 * _N + 2
_CONTROL_ROW, _INFLOW_ROW = 3 * _N, 3 * _N + 1
_RATE_ROW, _ACCELERATION_ROW = 3 * _N + 2, 3 * _N + 3
_STEPS = 1j * _H * np.eye(_ROWS + 2)
#: Extra unknowns after the 6 N blade values: collective input, theta_1c, theta_1s,
#: induced inflow ratio; their residual rows in the same order.
_C0, _T1C, _T1S, _LAM = 0, 1, 2, 3


def flight_hub(
    rotor: RotorModel, advance_ratio: float, shaft_angle: float, psi: Array
) -> HubMotion:
    r"""Return the motion of the hub frame of a blade at azimuths ``psi`` in forward flight.

    Parameters
    ----------
    rotor
        The rotor model (rotor speed, radius, gravity).
    advance_ratio
        :math:`\mu = V\cos\alpha_s/(\Omega R)` [-].
    shaft_angle
        :math:`\alpha_s` [rad], positive with the disk tilted forward.
    psi
        Azimuths of the blade, shape (n,) [rad].

    Returns
    -------
    HubMotion
        Velocity (Eq. 16.1 of the module docstring) and gravity of shape (n, 3) in the
        rotating hub components; no acceleration (steady flight); ``Omega n3``.

    Notes
    -----
    The hub moves forward (toward :math:`-N_1`, the body's aft axis) at ``V`` in a
    horizontal line; the shaft is tilted forward by :math:`\alpha_s`, so
    :math:`v_h = V(-\cos\alpha_s N_1 + \sin\alpha_s N_3)`, and the rotating axes are
    :math:`n_1 = \cos\psi N_1 + \sin\psi N_2`, :math:`n_2 = -\sin\psi N_1 + \cos\psi N_2`.
    """
    model = rotor.blade
    psi = np.asarray(psi, dtype=float)
    tip_speed = model.rotor_speed * model.radius
    mu, a = advance_ratio, shaft_angle
    c, s = np.cos(psi), np.sin(psi)
    velocity = tip_speed * np.stack([-mu * c, mu * s, np.full_like(psi, mu * math.tan(a))], 1)
    g = model.gravity
    gravity = g * np.stack([-math.sin(a) * c, math.sin(a) * s, np.full_like(psi, -math.cos(a))], 1)
    zero = np.zeros_like(velocity)
    omega = np.zeros_like(velocity)
    omega[:, 2] = model.rotor_speed
    return HubMotion(
        velocity=velocity,
        acceleration=zero,
        angular_velocity=omega,
        angular_acceleration=zero,
        gravity=gravity,
    )


def differentiation_matrix(n: int) -> Array:
    r"""Return the Fourier differentiation matrix of ``n`` (odd) equally spaced azimuths.

    Parameters
    ----------
    n
        Number of azimuths :math:`\psi_k = 2\pi k/n`, odd [-].

    Returns
    -------
    ndarray, shape (n, n)
        ``D`` with :math:`(D f)(\psi_k) = f'(\psi_k)` for every trigonometric polynomial
        of degree ``(n - 1)/2`` [1/rad].

    Notes
    -----
    :math:`D_{kj} = \tfrac12(-1)^{k-j}/\sin((k - j)\pi/n)`, :math:`D_{kk} = 0`
    (Trefethen, *Spectral Methods in MATLAB*, 2000, ch. 3, odd ``n``).

    Examples
    --------
    >>> import numpy as np
    >>> psi = 2 * np.pi * np.arange(9) / 9
    >>> bool(np.allclose(differentiation_matrix(9) @ np.sin(2 * psi), 2 * np.cos(2 * psi)))
    True
    """
    if n % 2 != 1:
        raise ValueError(f"differentiation_matrix: n = {n} must be odd")
    k = np.arange(n)
    d = k[:, None] - k[None, :]
    with np.errstate(divide="ignore"):
        D = 0.5 * (-1.0) ** d / np.sin(d * np.pi / n)
    D[d == 0] = 0.0
    out: Array = D
    return out


@dataclass(frozen=True, slots=True)
class PeriodicEquilibrium:
    """The periodic steady response of the blade over one revolution in forward flight.

    Values at the ``2 H + 1`` collocation azimuths; :meth:`harmonics` gives the real
    Fourier coefficients.
    """

    azimuths: Array  #: psi_k = 2 pi k / N [rad], shape (N,)
    q: Array  #: (u, v, w, zeta, beta, theta) at the azimuths, shape (N, 6) [m, rad]
    collective_input: float  #: c_0, the control input's mean [rad or m]
    cyclic: tuple[float, float]  #: (theta_1c, theta_1s) [rad]
    control_gain: float  #: g_c = dc/d theta of the rigid blade [rad/rad or m/rad]
    induced_inflow_ratio: float  #: lambda_i [-], the airloads' inflow
    inflow_ratio: float  #: lambda = mu tan(alpha_s) + lambda_i, through the hub plane [-]
    thrust: float  #: mean rotor thrust of b blades [N]
    hub_moments: tuple[float, float]  #: mean hub roll (about N1) and pitch (about N2) [N m]
    pitch_075: float  #: mean theta_0.75 over the revolution [rad]
    advance_ratio: float  #: mu [-]
    shaft_angle: float  #: alpha_s [rad]
    trim: str  #: ``flight.trim``
    iterations: int  #: Newton iterations at the last truncation [-]
    residual: float  #: final scaled residual [-]
    harmonic_change: float  #: change of the solution from H - 2 to H [-]
    flexbeam: tuple[FlexbeamSolution, ...]  #: flexbeam solution at each azimuth
    #: largest section angle of attack over the revolution at each lift station, of the
    #: forward-flow part (:func:`bearingless.hub_fixed.loading.forward_flow`; -inf where
    #: a station is never there) [rad]
    angles_of_attack: Array
    target: Target  #: the collective target (``Target.pitch``)
    key: bytes  #: :attr:`RotorModel.key` of the model it was solved for
    #: Drees' ``(k_x, k_y)`` of the steady inflow (``aero.inflow_distribution =
    #: "drees"``, Eq. 16.6), ``None`` for uniform inflow [-]
    drees: tuple[float, float] | None = None

    @property
    def harmonic_count(self) -> int:
        """``H``, the harmonics of the solution [-]."""
        return (len(self.azimuths) - 1) // 2

    def harmonics(self) -> Array:
        r"""Return the real Fourier coefficients of ``q``.

        Returns
        -------
        ndarray, shape (2 H + 1, 6)
            Rows ``q_0, q_1c, q_1s, q_2c, q_2s, ...``:
            :math:`q(\psi) = q_0 + \sum_m q_{mc}\cos m\psi + q_{ms}\sin m\psi` [m, rad].
        """
        return _fourier(self.q)

    def control_inputs(self, psi: Array) -> Array:
        r"""Return the control input ``c(psi)`` (Eq. 16.2) [rad or m], shape of ``psi``.

        Parameters
        ----------
        psi
            Azimuths [rad].

        Returns
        -------
        ndarray
            :math:`c_0 + g_c(\theta_{1c}\cos\psi + \theta_{1s}\sin\psi)`.
        """
        t1c, t1s = self.cyclic
        psi = np.asarray(psi, dtype=float)
        out: Array = self.collective_input + self.control_gain * (
            t1c * np.cos(psi) + t1s * np.sin(psi)
        )
        return out

    def orbit(self, psi: Array, rotor_speed: float) -> tuple[Array, Array, Array]:
        r"""Return ``q``, its time rate and acceleration on the orbit at ``psi``.

        Parameters
        ----------
        psi
            Azimuths [rad], shape (n,).
        rotor_speed
            :math:`\Omega` [rad/s].

        Returns
        -------
        tuple of ndarray
            Each (n, 6) [m, rad; /s; /s^2]: the trigonometric interpolant of the
            harmonics and :math:`\Omega\,d/d\psi`, :math:`\Omega^2 d^2/d\psi^2` of it.
        """
        coefficients = self.harmonics()
        H = (coefficients.shape[0] - 1) // 2
        m = np.arange(1, H + 1)
        d1 = np.zeros_like(coefficients)  # d/dpsi of the series
        d1[1::2] = m[:, None] * coefficients[2::2]
        d1[2::2] = -m[:, None] * coefficients[1::2]
        d2 = np.zeros_like(coefficients)
        d2[1::2] = m[:, None] * d1[2::2]
        d2[2::2] = -m[:, None] * d1[1::2]
        return (
            _evaluate_fourier(coefficients, psi),
            rotor_speed * _evaluate_fourier(d1, psi),
            rotor_speed**2 * _evaluate_fourier(d2, psi),
        )

    def control_rates(self, psi: Array, rotor_speed: float) -> tuple[Array, Array]:
        r"""Return the time rate and acceleration of the control input at ``psi``.

        Parameters
        ----------
        psi
            Azimuths [rad].
        rotor_speed
            :math:`\Omega` [rad/s].

        Returns
        -------
        tuple of ndarray
            :math:`\dot c = \Omega g_c(-\theta_{1c}\sin\psi + \theta_{1s}\cos\psi)` and
            :math:`\ddot c = -\Omega^2 g_c(\theta_{1c}\cos\psi + \theta_{1s}\sin\psi)`
            [/s, /s^2], shape of ``psi`` (Eq. 16.2; in case I the blade's pitch rate).
        """
        return _control_rates(
            self.control_gain, *self.cyclic, np.asarray(psi, dtype=float), rotor_speed
        )

    def inflow_gradients(self, psi: Array) -> Array | None:
        r"""Return the steady inflow gradient ``(g1, g2)`` at ``psi``, or ``None`` (uniform).

        Parameters
        ----------
        psi
            Azimuths [rad], shape (n,).

        Returns
        -------
        ndarray or None
            (n, 2): Drees' :math:`\lambda_i(k_x\cos\psi + k_y\sin\psi)` and
            :math:`\lambda_i(k_y\cos\psi - k_x\sin\psi)`, the gradients along the
            blade's ``n1`` and ``n2`` of the airloads' linear inflow (Eq. 16.6).
        """
        if self.drees is None:
            return None
        kx, ky = self.drees
        return _drees_gradients(self.induced_inflow_ratio, kx, ky, np.asarray(psi, dtype=float))

    def mean_state(self, rotor: RotorModel) -> Equilibrium:
        """Return the revolution's mean as an :class:`Equilibrium` (tables, blade loading).

        Parameters
        ----------
        rotor
            The rotor model it was solved for.

        Returns
        -------
        Equilibrium
            ``q`` the zeroth harmonic, the collective input, the induced inflow, the
            mean thrust and pitch, the flexbeam at ``psi = 0``, the largest angles of
            attack over the revolution; no tangents (no continuation).
        """
        zero = np.zeros(_N + 2)
        fb = self.flexbeam[0]
        return Equilibrium(
            q=self.harmonics()[0].copy(),
            control_input=self.collective_input,
            inflow_ratio=self.induced_inflow_ratio,
            thrust=self.thrust,
            pitch_075=self.pitch_075,
            flexbeam=fb,
            tip_stiffness=tip_stiffness(fb),
            iterations=self.iterations,
            residual=self.residual,
            target=self.target,
            tangent=zero,
            inflow_tangent=zero,
            key=rotor.key,
            angles_of_attack=self.angles_of_attack,
        )

    def to_dict(self) -> dict[str, Any]:
        """Return the JSON record of the flight state (``analyze --json``, ``flight``).

        Returns
        -------
        dict
            Advance ratio, shaft angle, trim, cyclic, inflow ratios, thrust, hub
            moments, harmonics and convergence, and ``tip_harmonics``: per coordinate
            the coefficients ``[q_0, q_1c, q_1s, q_2c, q_2s, ...]`` [m, rad].
        """
        coefficients = self.harmonics()
        return {
            "advance_ratio": self.advance_ratio,
            "shaft_angle": self.shaft_angle,
            "trim": self.trim,
            "cyclic": [float(self.cyclic[0]), float(self.cyclic[1])],
            "inflow_ratio": self.inflow_ratio,
            "induced_inflow_ratio": self.induced_inflow_ratio,
            "thrust": self.thrust,
            "hub_moments": [float(self.hub_moments[0]), float(self.hub_moments[1])],
            "harmonics": self.harmonic_count,
            "harmonic_change": self.harmonic_change,
            "iterations": self.iterations,
            "residual": self.residual,
            "tip_harmonics": {
                name: coefficients[:, i].tolist() for i, name in enumerate(BLADE_DOFS)
            },
        } | ({} if self.drees is None else {"drees": [float(k) for k in self.drees]})


def _drees_coefficients(mu: float, lam_total: Any) -> tuple[Any, float]:
    r"""Return Drees' ``(k_x, k_y)`` at the total inflow ``lam_total`` (complex steps pass).

    :func:`bearingless.rotor.drees_inflow_gradients` in a form analytic in
    :math:`\lambda` and free of cancellation near hover:
    :math:`\tan(\chi/2) = \mu/(\sqrt{\mu^2 + \lambda^2} + |\lambda|)`.
    """
    sign = np.where(np.real(lam_total) < 0.0, -1.0, 1.0)
    root = np.sqrt(mu * mu + lam_total * lam_total)
    kx = 4.0 / 3.0 * (mu / (root + sign * lam_total) - 1.8 * mu * root)
    return kx, -2.0 * mu


def _drees_gradients(lam_i: Any, kx: Any, ky: float, psi: Array) -> Array:
    """Return ``(g1, g2)`` (n, 2) of Drees' inflow in the blade's rotating axes (Eq. 16.6)."""
    cos, sin = np.cos(psi), np.sin(psi)
    out: Array = np.stack([lam_i * (kx * cos + ky * sin), lam_i * (ky * cos - kx * sin)], axis=-1)
    return out


def _control_rates(
    gain: float, t1c: float, t1s: float, psi: Array, Omega: float
) -> tuple[Array, Array]:
    """Return the rate and acceleration of the cyclic input (Eq. 16.2) [/s, /s^2]."""
    cos, sin = np.cos(psi), np.sin(psi)
    rate: Array = (Omega * gain) * (t1s * cos - t1c * sin)
    acceleration: Array = -(Omega**2 * gain) * (t1c * cos + t1s * sin)
    return rate, acceleration


def _fourier(values: Array) -> Array:
    """Return the real Fourier coefficients (rows 0, 1c, 1s, ...) of samples (N, ...)."""
    n = values.shape[0]
    H = (n - 1) // 2
    c = np.fft.rfft(values, axis=0) / n
    out = np.empty((2 * H + 1, *values.shape[1:]))
    out[0] = c[0].real
    out[1::2] = 2.0 * c[1 : H + 1].real
    out[2::2] = -2.0 * c[1 : H + 1].imag
    return out


def _evaluate_fourier(coefficients: Array, psi: Array) -> Array:
    """Return the trigonometric polynomial of :func:`_fourier` coefficients at ``psi``."""
    H = (coefficients.shape[0] - 1) // 2
    m = np.arange(1, H + 1)
    arg = np.outer(psi, m)
    out: Array = (
        coefficients[0] + np.cos(arg) @ coefficients[1::2] + np.sin(arg) @ coefficients[2::2]
    )
    return out


@dataclass(frozen=True, slots=True)
class _Problem:
    """The constants of one periodic solve."""

    rotor: RotorModel
    target: float  #: theta_0.75 mean [rad]
    mu: float
    alpha_s: float
    trim: str
    cyclic: tuple[float, float]  #: given (fixed) or starting (zero_moment) cyclic [rad]
    solve_inflow: bool
    fixed_inflow: float  #: lambda_i when not solved [-]
    drees: bool  #: Drees' linear steady inflow (``aero.inflow_distribution``)
    gain: float  #: g_c
    #: complex-step rows per azimuth: ``_ROWS``, or ``_ROWS + 2`` with the input's rate
    #: and acceleration when the input is the blade pitch (case I)
    rows: int
    scale: Array  #: per-row scales of the 6 rows of one azimuth
    moment_scale: float  #: scale of the hub-moment rows [N m]
    tol_flexbeam: float


@dataclass(frozen=True, slots=True)
class _Iterate:
    """Residual of the collocation equations at one Newton iterate and what it came from.

    With the derivatives the Jacobian is assembled from (:func:`_jacobian`).
    """

    R: Array
    flexbeam: tuple[FlexbeamSolution, ...]
    thrust: float
    moments: tuple[float, float]
    pitch: float
    alpha: Array  #: angles of attack (N, G) at the azimuths [rad]
    G: Array  #: d R_k / d q_k at fixed rates, (N, 6, 6)
    Cr: Array  #: d R_k / d q'_k, (N, 6, 6)
    Mr: Array  #: d R_k / d q''_k, (N, 6, 6)
    dc: Array  #: d R_k / d c, (N, 6)
    #: d R_k / d theta_1c and d theta_1s through the input's rate and acceleration
    #: (case I), (2, N, 6), or ``None``
    d_cyclic_rates: Array | None
    dlam: Array  #: d R_k / d lambda_i, (N, 6)
    #: complex-step derivatives of the mean pitch, hub roll and pitch moments and mean
    #: thrust rows, weighted per azimuth, (4, N, rows)
    extra: Array
    #: their derivatives in theta_1c and theta_1s through the input's rate and
    #: acceleration (case I), (2, 4), or ``None``
    extra_cyclic_rates: Array | None


def _problem(rotor: RotorModel) -> _Problem:
    cfg, model = rotor.cfg, rotor.blade
    flight = cfg.flight
    system = rotor.control.system
    gain = system.initial_input(1.0, 0.0, 0.0) - system.initial_input(0.0, 0.0, 0.0)
    Omega, Omega_0 = model.rotor_speed, cfg.rotor.nominal_speed
    F0 = model.mass * model.radius * max(Omega**2, 1e-6 * Omega_0**2)
    F0 = max(F0, model.mass * model.gravity)
    scale = np.empty(_N)
    scale[TRANSLATION] = F0
    scale[ROTATION] = F0 * model.radius
    EA = max(
        [rotor.flexbeam.axial_stiffness] + [s.axial_stiffness for s in rotor.flexbeam.sections]
    )
    return _Problem(
        rotor=rotor,
        target=float(cfg.analysis.pitch),
        mu=float(flight.advance_ratio),
        alpha_s=float(flight.shaft_angle),
        trim=flight.trim,
        cyclic=(float(flight.cyclic[0]), float(flight.cyclic[1])),
        solve_inflow=rotor.inflow_is_solved,
        fixed_inflow=rotor.fixed_inflow_ratio(),
        drees=cfg.aero.inflow_distribution == "drees" and float(flight.advance_ratio) > 0.0,
        gain=float(gain),
        rows=_ROWS + 2 if system.input_is_blade_pitch else _ROWS,
        scale=scale,
        moment_scale=F0 * model.radius * model.blades,
        tol_flexbeam=max(0.1 * cfg.solver.tolerance * F0 / EA, 1e-15),
    )


def _residual(
    p: _Problem,
    x: Array,
    psi: Array,
    D: Array,
    flexbeam_start: tuple[FlexbeamSolution | None, ...],
) -> _Iterate:
    """Return the residual of the collocation equations at ``x`` and its derivatives.

    One batch of blade loads (``p.rows`` complex-step rows per azimuth) and a flexbeam
    pose solve per azimuth; where an azimuth's pose and start equal the previous
    azimuth's (every azimuth of a start from hover), its solution is reused.
    """
    rotor, model = p.rotor, p.rotor.blade
    N = psi.size
    n6 = _N * N
    Omega = model.rotor_speed
    q = x[:n6].reshape(N, _N)
    c0, t1c, t1s, lam = x[n6:]
    qd, qdd = (Omega * D) @ q, (Omega**2 * (D @ D)) @ q
    cos, sin = np.cos(psi), np.sin(psi)
    control = c0 + p.gain * (t1c * cos + t1s * sin)
    # one batch: p.rows complex-step rows per azimuth
    rows = p.rows
    steps = _STEPS[:rows, :rows]
    Q = np.repeat(q, rows, axis=0) + np.tile(steps[:, :_N], (N, 1))
    QD = np.repeat(qd, rows, axis=0) + np.tile(steps[:, _N : 2 * _N], (N, 1))
    QDD = np.repeat(qdd, rows, axis=0) + np.tile(steps[:, 2 * _N : 3 * _N], (N, 1))
    C = np.repeat(control, rows) + np.tile(steps[:, _CONTROL_ROW], N)
    LAM = lam + np.tile(steps[:, _INFLOW_ROW], N)
    hub = flight_hub(rotor, p.mu, p.alpha_s, np.repeat(psi, rows))
    rates = None
    if rows > _ROWS:
        # case I: the blade pitch turns at the input's rate (docs/theory.md 16.2)
        rate, acceleration = _control_rates(p.gain, t1c, t1s, psi, Omega)
        rates = (
            np.repeat(rate, rows) + np.tile(steps[:, _RATE_ROW], N),
            np.repeat(acceleration, rows) + np.tile(steps[:, _ACCELERATION_ROW], N),
        )
    gradient = None
    if p.drees:
        # Drees' steady inflow, a function of the (complex-stepped) lambda_i (Eq. 16.6)
        kx, ky = _drees_coefficients(p.mu, p.mu * math.tan(p.alpha_s) + LAM)
        gradient = _drees_gradients(LAM, kx, ky, np.repeat(psi, rows))
    loads = blade_loads(rotor, Q, QD, QDD, C, LAM, hub, gradient, control_rates=rates)
    L = np.concatenate([loads.force, loads.moment], axis=1).reshape(N, rows, 6)
    H = loads.pose.H.reshape(N, rows, 3, 3)
    C_el = loads.pose.C_el.reshape(N, rows, 3, 3)[:, 0].real
    # moment about the hub center of the loads on the blade (= the flexbeam's root
    # moment at the solution), and the thrust and pitch, all complex-step batches
    r_P = loads.pose.tip
    M_O = (loads.moment + cross(r_P, loads.force)).reshape(N, rows, 3)
    thrust = (model.blades * loads.aero_force[:, 2]).reshape(N, rows)
    pitch = pitch_075(loads.pose).reshape(N, rows)
    alpha = loads.angle_of_attack.reshape(N, rows, -1)[:, 0].real

    solutions: list[FlexbeamSolution] = []
    cfg = rotor.cfg
    for k in range(N):
        u_k = q[k, TRANSLATION]
        if (
            k > 0
            and flexbeam_start[k] is flexbeam_start[k - 1]
            and np.array_equal(u_k, q[k - 1, TRANSLATION])
            and np.array_equal(C_el[k], C_el[k - 1])
        ):
            solutions.append(solutions[-1])  # the same pose from the same start
            continue
        solutions.append(
            solve_tip_pose(
                rotor.flexbeam,
                u_k.copy(),
                np.ascontiguousarray(C_el[k]),
                guess=flexbeam_start[k],
                steps=cfg.solver.flexbeam_steps,
                tol=p.tol_flexbeam,
                max_iter=cfg.solver.max_iterations,
            )
        )
    K_tip = np.array([tip_stiffness(fb) for fb in solutions])
    tip_loads = np.array([np.concatenate((fb.tip_force, fb.tip_moment)) for fb in solutions])
    T = np.tile(np.eye(_N), (N, 1, 1))
    T[:, ROTATION, ROTATION] = H[:, 0].real
    TT = T.transpose(0, 2, 1)
    unbalance = L[:, 0].real - tip_loads
    R = np.zeros(n6 + 4)
    R[:n6] = (TT @ unbalance[:, :, None]).ravel()
    TdL = TT @ (L.imag.transpose(0, 2, 1) / _H)  # (N, 6, rows)
    G = TdL[:, :, :_N] - TT @ K_tip @ T
    # the change of T^T with the rotation coordinates
    G[:, ROTATION, ROTATION] += (
        np.einsum("ka,kiaj->kji", unbalance[:, ROTATION], H[:, 3:6].imag) / _H
    )

    b = model.blades
    mean = np.full(N, 1.0 / N)
    batches = np.stack(
        [
            pitch,
            M_O[..., 0] * cos[:, None] - M_O[..., 1] * sin[:, None],
            M_O[..., 0] * sin[:, None] + M_O[..., 1] * cos[:, None],
            thrust,
        ]
    )
    weights = np.stack([mean, b * mean, b * mean, mean])
    pitch_mean, roll, pitch_m, thrust_mean = (weights * batches[:, :, 0].real).sum(axis=1)
    R[n6 + _C0] = pitch_mean - p.target
    # mean hub moments of b blades in the nonrotating axes (Eq. 16.4)
    if p.trim == "zero_moment":
        R[n6 + _T1C], R[n6 + _T1S] = roll, pitch_m
    else:
        R[n6 + _T1C] = t1c - p.cyclic[0]
        R[n6 + _T1S] = t1s - p.cyclic[1]
    if p.solve_inflow:
        # Glauert (Eq. 16.5): lambda_i sqrt(mu^2 + lambda^2) - C_T / 2
        lam_total = p.mu * math.tan(p.alpha_s) + lam
        R[n6 + _LAM] = lam * math.sqrt(p.mu**2 + lam_total**2) - 0.5 * thrust_mean / _norm(p)
    else:
        R[n6 + _LAM] = lam - p.fixed_inflow
    extra = batches.imag / _H * weights[:, :, None]
    d_cyclic_rates = extra_cyclic_rates = None
    if rows > _ROWS:
        # d(rate, acceleration)/d(theta_1c, theta_1s) at each azimuth, (2, 2, N)
        chain = np.array(
            [
                [-Omega * p.gain * sin, -(Omega**2) * p.gain * cos],
                [Omega * p.gain * cos, -(Omega**2) * p.gain * sin],
            ]
        )
        d_rates = TdL[:, :, _RATE_ROW : _ACCELERATION_ROW + 1]  # (N, 6, 2)
        d_cyclic_rates = np.einsum("crk,kar->cka", chain, d_rates)
        e_rates = extra[:, :, _RATE_ROW : _ACCELERATION_ROW + 1]  # (4, N, 2)
        extra_cyclic_rates = np.einsum("crk,bkr->cb", chain, e_rates)
    return _Iterate(
        R=R,
        flexbeam=tuple(solutions),
        thrust=float(thrust_mean),
        moments=(float(roll), float(pitch_m)),
        pitch=float(pitch_mean),
        alpha=alpha,
        G=G,
        Cr=TdL[:, :, _N : 2 * _N],
        Mr=TdL[:, :, 2 * _N : 3 * _N],
        dc=TdL[:, :, _CONTROL_ROW],
        d_cyclic_rates=d_cyclic_rates,
        dlam=TdL[:, :, _INFLOW_ROW],
        extra=extra,
        extra_cyclic_rates=extra_cyclic_rates,
    )


def _norm(p: _Problem) -> float:
    r"""Return :math:`\rho \pi R^2 (\Omega R)^2`, the thrust of unit C_T [N]."""
    model = p.rotor.blade
    R_ = model.radius
    return float(model.air_density * math.pi * R_**2 * (model.rotor_speed * R_) ** 2)


def _jacobian(p: _Problem, x: Array, psi: Array, D: Array, it: _Iterate) -> Array:
    r"""Return the exact Jacobian of the collocation equations at the iterate ``x``.

    The blocks of the module docstring from the derivatives :func:`_residual` kept:
    :math:`G_k\delta_{kj} + \Omega C_k D_{kj} + \Omega^2 M_k (D^2)_{kj}`, the control
    and inflow columns, and the gradients of the pitch, moment and inflow rows.
    """
    N = psi.size
    n6 = _N * N
    n = n6 + 4
    Omega = p.rotor.blade.rotor_speed
    D1, D2 = Omega * D, Omega**2 * (D @ D)
    cos, sin = np.cos(psi), np.sin(psi)
    J = np.zeros((n, n))
    J[:n6, :n6] = _assemble(it.G, it.Cr, it.Mr, D1, D2)
    J[:n6, n6 + _C0] = it.dc.ravel()
    J[:n6, n6 + _T1C] = (it.dc * (p.gain * cos)[:, None]).ravel()
    J[:n6, n6 + _T1S] = (it.dc * (p.gain * sin)[:, None]).ravel()
    if it.d_cyclic_rates is not None:
        J[:n6, n6 + _T1C] += it.d_cyclic_rates[0].ravel()
        J[:n6, n6 + _T1S] += it.d_cyclic_rates[1].ravel()
    J[:n6, n6 + _LAM] = it.dlam.ravel()
    # gradients of sum_k w_k f_k for the weighted complex-step batches f (N, rows)
    d = it.extra
    grad = np.zeros((4, n))
    grad[:, :n6] = (
        d[:, :, :_N]
        + np.einsum("kj,rka->rja", D1, d[:, :, _N : 2 * _N])
        + np.einsum("kj,rka->rja", D2, d[:, :, 2 * _N : 3 * _N])
    ).reshape(4, n6)
    dc = d[:, :, _CONTROL_ROW]
    grad[:, n6 + _C0] = dc.sum(axis=1)
    grad[:, n6 + _T1C] = p.gain * (dc * cos).sum(axis=1)
    grad[:, n6 + _T1S] = p.gain * (dc * sin).sum(axis=1)
    if it.extra_cyclic_rates is not None:
        grad[:, n6 + _T1C] += it.extra_cyclic_rates[0]
        grad[:, n6 + _T1S] += it.extra_cyclic_rates[1]
    grad[:, n6 + _LAM] = d[:, :, _INFLOW_ROW].sum(axis=1)
    g_pitch075, g_roll, g_pitch, g_thrust = grad
    J[n6 + _C0] = g_pitch075
    if p.trim == "zero_moment":
        J[n6 + _T1C], J[n6 + _T1S] = g_roll, g_pitch
    else:
        J[n6 + _T1C, n6 + _T1C] = J[n6 + _T1S, n6 + _T1S] = 1.0
    if p.solve_inflow:
        lam = x[n6 + _LAM]
        lam_total = p.mu * math.tan(p.alpha_s) + lam
        S = math.sqrt(p.mu**2 + lam_total**2)
        J[n6 + _LAM] = -0.5 * g_thrust / _norm(p)
        J[n6 + _LAM, n6 + _LAM] += S + lam * lam_total / S
    else:
        J[n6 + _LAM, n6 + _LAM] = 1.0
    return J


def _assemble(G: Array, Cr: Array, Mr: Array, D1: Array, D2: Array) -> Array:
    """Return d R / d q of the collocation: block diagonal G plus the rate couplings."""
    N = G.shape[0]
    J = np.einsum("kab,kj->kajb", Cr, D1) + np.einsum("kab,kj->kajb", Mr, D2)
    k = np.arange(N)
    J[k, :, k, :] += G
    out: Array = J.reshape(N * _N, N * _N)
    return out


def _scales(p: _Problem, N: int) -> Array:
    s = np.concatenate([np.tile(p.scale, N), [1.0, p.moment_scale, p.moment_scale, 1.0]])
    if p.trim != "zero_moment":
        s[-3:-1] = 1.0
    out: Array = s
    return out


@dataclass(frozen=True, slots=True)
class _Solve:
    """Newton's method at one truncation: the solution and the last residual evaluated."""

    x: Array  #: the solution
    #: the last residual evaluated: at ``x`` when ``verified``, else at the iterate
    #: before the last Newton step (its flexbeam shapes start the next solves)
    iterate: _Iterate
    iterations: int  #: residual evaluations at this truncation [-]
    residual: float  #: scaled residual at ``x`` (predicted when not ``verified``) [-]
    verified: bool  #: the residual was evaluated at ``x``


def _newton(
    p: _Problem,
    x: Array,
    psi: Array,
    flexbeam_start: tuple[FlexbeamSolution | None, ...],
    done: int = 0,
) -> _Solve:
    r"""Return Newton's solution of the collocation equations at the azimuths ``psi``.

    Damped only to keep the blade angles' and cyclic's steps below 0.2 rad. In the
    quadratic regime the last step is not checked here: once a full step leaves a
    predicted residual :math:`r_k^3 / r_{k-1}^2` below ``tol / 100`` (and
    :math:`r_k < \sqrt{tol}`), the stepped iterate is returned unverified, its flexbeam
    shapes those of the iterate before; :func:`_verified` evaluates it where it is
    the answer (the last truncation), saving the evaluation at a truncation that only
    starts the next. ``done``: evaluations already spent on this truncation.
    """
    cfg = p.rotor.cfg
    tol, max_iter = cfg.solver.tolerance, cfg.solver.max_iterations
    D = differentiation_matrix(psi.size)
    scale = _scales(p, psi.size)
    start = flexbeam_start
    res = math.inf
    previous: float | None = None
    n6 = _N * psi.size
    for iteration in range(done + 1, max_iter + 1):
        it = _residual(p, x, psi, D, start)
        start = it.flexbeam
        res = float(np.max(np.abs(it.R / scale)))
        logger.debug("periodic equilibrium, N = %d, iteration %d: %.3e", psi.size, iteration, res)
        if res < tol:
            return _Solve(x, it, iteration, res, True)
        try:
            dx = np.linalg.solve(_jacobian(p, x, psi, D, it), -it.R)
        except np.linalg.LinAlgError as exc:
            raise ConvergenceError(
                f"periodic equilibrium: singular Jacobian at iteration {iteration} "
                f"({_operating_point(p)})"
            ) from exc
        angles = np.abs(dx[:n6].reshape(-1, _N)[:, ROTATION])
        largest = max(float(angles.max(initial=0.0)), abs(dx[n6 + _T1C]), abs(dx[n6 + _T1S]))
        factor = min(1.0, 0.2 / max(largest, 1e-300))
        x = x + factor * dx
        if factor == 1.0 and previous is not None and iteration < max_iter:
            predicted = res**3 / previous**2
            if res < math.sqrt(tol) and predicted < 1e-2 * tol:
                return _Solve(x, it, iteration, predicted, False)
        previous = res
    raise ConvergenceError(
        f"periodic equilibrium did not converge in {max_iter} iterations with "
        f"{(psi.size - 1) // 2} harmonics at {_operating_point(p)} "
        f"(residual {res:.2e} > {tol:.0e})"
    )


def _verified(p: _Problem, s: _Solve, psi: Array) -> _Solve:
    """Return ``s`` with its residual evaluated at its solution (Newton goes on if needed)."""
    while not s.verified:
        s = _newton(p, s.x, psi, s.iterate.flexbeam, s.iterations)
    return s


def _operating_point(p: _Problem) -> str:
    return (
        f"Omega = {p.rotor.blade.rotor_speed:.4g} rad/s, theta_0.75 = {p.target:.4g} rad, "
        f"mu = {p.mu:.4g}, alpha_s = {p.alpha_s:.4g} rad"
    )


def _azimuths(H: int) -> Array:
    n = 2 * H + 1
    out: Array = 2.0 * np.pi * np.arange(n) / n
    return out


def solve_periodic_equilibrium(
    rotor: RotorModel,
    *,
    start: Equilibrium | None = None,
    orbit: PeriodicEquilibrium | None = None,
) -> PeriodicEquilibrium:
    r"""Return the trimmed periodic equilibrium of the blade in forward flight.

    Parameters
    ----------
    rotor
        The rotor model; its configuration's ``[flight]`` gives the flight state,
        ``analysis.pitch`` the mean :math:`\theta_{0.75}`.
    start
        A hover equilibrium to start from (default: solved here at ``analysis.pitch``
        by :func:`bearingless.hub_fixed.solve_equilibrium`).
    orbit
        A periodic equilibrium at a neighbouring configuration (a sweep's previous
        point, a trim's previous iterate) to start from instead: its trigonometric
        interpolant at the first truncation's azimuths, its control and inflow, its
        flexbeam shapes. The truncations and the solution are those of a start from
        hover; only the Newton iterations to reach them are fewer.

    Returns
    -------
    PeriodicEquilibrium
        The converged periodic response, control and inflow.

    Raises
    ------
    ConvergenceError
        When Newton's method does not converge at a truncation, or the harmonics do
        not settle by ``H = 24``; the message names the operating point and the
        residual or change.

    Notes
    -----
    Module docstring, Eqs. 16.1-16.5: harmonic balance by trigonometric collocation at
    ``2 H + 1`` azimuths, Newton with the exact Jacobian, ``H = 4, 6, 8, ...`` until the
    largest change of a harmonic (translations over the flexbeam length, angles in
    rad) is below :data:`HARMONIC_TOLERANCE`; each truncation starts from the previous
    one's trigonometric interpolant.
    """
    p = _problem(rotor)
    H = FIRST_HARMONICS
    psi = _azimuths(H)
    fb_start: tuple[FlexbeamSolution | None, ...]
    if orbit is not None:
        q0 = _evaluate_fourier(orbit.harmonics(), psi)
        lam0 = orbit.induced_inflow_ratio if p.solve_inflow else p.fixed_inflow
        c0, (t1c, t1s) = orbit.collective_input, orbit.cyclic
        if p.trim != "zero_moment":
            t1c, t1s = p.cyclic
        x = np.concatenate([q0.ravel(), [c0, t1c, t1s, lam0]])
        at = np.rint(psi / (2.0 * np.pi) * orbit.azimuths.size).astype(int) % orbit.azimuths.size
        fb_start = tuple(orbit.flexbeam[j] for j in at)
    else:
        if start is None:
            start = solve_equilibrium(rotor, Target.pitch(p.target))
        lam0 = start.inflow_ratio if p.solve_inflow else p.fixed_inflow
        if p.solve_inflow and p.mu > 0.0:
            # Glauert's inflow of the hover thrust, the forward-flight start
            model = rotor.blade
            R_ = model.radius
            rho_A_V2 = model.air_density * math.pi * R_**2 * (model.rotor_speed * R_) ** 2
            c_t = start.thrust / rho_A_V2
            lam0 = float(glauert_inflow(c_t, p.mu, p.alpha_s)) - p.mu * math.tan(p.alpha_s)
        x = np.concatenate(
            [np.tile(start.q, psi.size), [start.control_input, p.cyclic[0], p.cyclic[1], lam0]]
        )
        fb_start = (start.flexbeam,) * psi.size
    s = _newton(p, x, psi, fb_start)
    weights = np.array([1.0 / rotor.flexbeam.length] * 3 + [1.0] * 3)

    def harmonic_change(x_new: Array, coefficients: Array) -> float:
        new = _fourier(x_new[: x_new.size - 4].reshape(-1, _N))
        padded = np.zeros_like(new)
        padded[: coefficients.shape[0]] = coefficients
        return float(np.max(np.abs(new - padded) * weights))

    change = math.inf
    while True:
        coefficients = _fourier(s.x[: _N * psi.size].reshape(-1, _N))
        H_next = H + 2
        if H_next > MAX_HARMONICS:
            raise ConvergenceError(
                f"periodic equilibrium: harmonics changed by {change:.1e} "
                f"(> {HARMONIC_TOLERANCE:.0e}) up to H = {H} at {_operating_point(p)}"
            )
        psi_next = _azimuths(H_next)
        q_next = _evaluate_fourier(coefficients, psi_next)
        nearest = np.rint(psi_next / (2.0 * np.pi) * psi.size).astype(int) % psi.size
        x_next = np.concatenate([q_next.ravel(), s.x[_N * psi.size :]])
        fb_next = tuple(s.iterate.flexbeam[j] for j in nearest)
        s_next = _newton(p, x_next, psi_next, fb_next)
        change = harmonic_change(s_next.x, coefficients)
        if change < HARMONIC_TOLERANCE:
            # the answer: its residual evaluated at it (Newton goes on if that is not
            # below tol), which the truncations before did not need (_newton)
            s_next = _verified(p, s_next, psi_next)
            change = harmonic_change(s_next.x, coefficients)
        H, psi, s = H_next, psi_next, s_next
        if change < HARMONIC_TOLERANCE:
            break
    x, it = s.x, s.iterate
    n6 = _N * psi.size
    c0, t1c, t1s, lam = (float(v) for v in x[n6:])
    return PeriodicEquilibrium(
        azimuths=psi,
        q=x[:n6].reshape(-1, _N).copy(),
        collective_input=c0,
        cyclic=(t1c, t1s),
        control_gain=p.gain,
        induced_inflow_ratio=lam,
        inflow_ratio=p.mu * math.tan(p.alpha_s) + lam,
        thrust=it.thrust,
        hub_moments=it.moments,
        pitch_075=it.pitch,
        advance_ratio=p.mu,
        shaft_angle=p.alpha_s,
        trim=p.trim,
        iterations=s.iterations,
        residual=s.residual,
        harmonic_change=change,
        flexbeam=it.flexbeam,
        # the forward-flow part only (loading.forward_flow; docs/theory.md 16.5)
        angles_of_attack=np.where(forward_flow(rotor, p.mu, psi), it.alpha, -np.inf).max(axis=0),
        target=Target.pitch(p.target),
        key=rotor.key,
        drees=(
            (float(_drees_coefficients(p.mu, p.mu * math.tan(p.alpha_s) + lam)[0]), -2.0 * p.mu)
            if p.drees
            else None
        ),
    )


@dataclass(frozen=True, slots=True)
class PeriodicLinearization:
    """The exact periodic ``M(psi), C(psi), K(psi)`` about a periodic equilibrium."""

    rotor: RotorModel  #: the rotor model
    equilibrium: PeriodicEquilibrium  #: the orbit linearized about
    #: systems prepared in one batch, by azimuth (:meth:`at_hill_azimuths`)
    prepared: dict[float, LinearSystem] = dataclasses.field(default_factory=dict)

    @classmethod
    def at_hill_azimuths(
        cls, rotor: RotorModel, equilibrium: PeriodicEquilibrium
    ) -> PeriodicLinearization:
        """Return the linearization with the 64 azimuths of Hill's method prepared.

        Parameters
        ----------
        rotor
            The rotor model.
        equilibrium
            The orbit linearized about.

        Returns
        -------
        PeriodicLinearization
            The systems of :func:`periodic_linearization` at the 64 azimuths (one
            batch of blade loads), except the flexbeam's tip stiffness: the
            trigonometric interpolant of the orbit's own ``2 H + 1`` flexbeam
            solutions, no new pose solves (``docs/theory.md`` 16.4; the exponents
            equal those of 64 pose solves to 6e-12 of max |s|).
        """
        psi = 2.0 * np.pi * np.arange(_HILL_SAMPLES) / _HILL_SAMPLES
        systems = _linearize(rotor, equilibrium, psi, _tip_stiffness_series(equilibrium, psi))
        return cls(rotor, equilibrium, dict(zip(psi.tolist(), systems, strict=True)))

    def __call__(self, psi: float) -> tuple[Array, Array, Array]:
        """Return ``(M, C, K)`` at the azimuth ``psi`` [rad] (:func:`periodic_linearization`)."""
        system = self.prepared.get(float(psi))
        if system is None:
            system = periodic_linearization(self.rotor, self.equilibrium, np.array([psi]))[0]
        return system.M, system.C, system.K


def periodic_linearization(
    rotor: RotorModel, eq: PeriodicEquilibrium, psi: Array
) -> list[LinearSystem]:
    r"""Return the exact linearization about the periodic orbit at azimuths ``psi``.

    Parameters
    ----------
    rotor
        The rotor model.
    eq
        The periodic equilibrium.
    psi
        Azimuths [rad], shape (n,).

    Returns
    -------
    list of LinearSystem
        ``M, C, K`` at each azimuth, rotating frame, coordinates
        ``(u, v, w, zeta, beta, theta)``.

    Notes
    -----
    As :func:`bearingless.hub_fixed.linearize_hub_fixed` (complex steps of ``q``,
    ``q'``, ``q''``; :math:`K = T^T(K_{tip}T - \partial L_b/\partial q)`, the change of
    :math:`T^T` dropping out on the orbit; the flexbeam's structural damping), at the
    state :math:`q(\psi), \dot q(\psi), \ddot q(\psi)` of the trigonometric interpolant
    of the orbit, the control input :math:`c(\psi)` and the hub motion of
    :func:`flight_hub`; control and inflow frozen.
    """
    return _linearize(rotor, eq, psi, None)


def _tip_stiffness_series(eq: PeriodicEquilibrium, psi: Array) -> Array:
    """Return the flexbeam's tip stiffness at ``psi`` by trigonometric interpolation.

    The orbit's own ``2 H + 1`` flexbeam solutions (those of its last Newton iterate)
    give ``K_tip`` at the collocation azimuths; its interpolant of degree ``H``, the
    orbit's own truncation, gives the values between (``docs/theory.md`` 16.4).
    """
    samples = np.array([tip_stiffness(fb).ravel() for fb in eq.flexbeam])
    out: Array = _evaluate_fourier(_fourier(samples), np.atleast_1d(psi)).reshape(-1, _N, _N)
    return out


def _linearize(
    rotor: RotorModel, eq: PeriodicEquilibrium, psi: Array, tip_stiffnesses: Array | None
) -> list[LinearSystem]:
    """:func:`periodic_linearization`; ``tip_stiffnesses`` (n, 6, 6) given: no pose solves."""
    model = rotor.blade
    psi = np.atleast_1d(np.asarray(psi, dtype=float))
    Omega = model.rotor_speed
    q, qd, qdd = eq.orbit(psi, Omega)
    n = psi.size
    rows = 3 * _N
    steps = _STEPS[:rows, : 3 * _N]
    loads = blade_loads(
        rotor,
        np.repeat(q, rows, axis=0) + np.tile(steps[:, :_N], (n, 1)),
        np.repeat(qd, rows, axis=0) + np.tile(steps[:, _N : 2 * _N], (n, 1)),
        np.repeat(qdd, rows, axis=0) + np.tile(steps[:, 2 * _N :], (n, 1)),
        np.repeat(eq.control_inputs(psi), rows),
        eq.induced_inflow_ratio,
        flight_hub(rotor, eq.advance_ratio, eq.shaft_angle, np.repeat(psi, rows)),
        eq.inflow_gradients(np.repeat(psi, rows)),
        control_rates=eq.control_rates(np.repeat(psi, rows), Omega),
    )
    L = np.concatenate([loads.force, loads.moment], axis=1).reshape(n, rows, 6)
    Hm = loads.pose.H.reshape(n, rows, 3, 3)
    C_el = loads.pose.C_el.reshape(n, rows, 3, 3)
    cfg = rotor.cfg
    beta = cfg.flexbeam.damping_coefficient
    tol_flexbeam = _problem(rotor).tol_flexbeam
    nearest = np.rint(psi / (2.0 * np.pi) * eq.azimuths.size).astype(int) % eq.azimuths.size
    # the flexbeam from the orbit's nearest azimuth, or from the previous of ``psi``
    # when that is nearer (Hill's 64 azimuths: 0.1 rad apart, the orbit's 0.5 / H)
    apart = np.abs(np.angle(np.exp(1j * (psi - eq.azimuths[nearest]))))
    step = np.abs(np.angle(np.exp(1j * np.diff(psi, prepend=np.nan))))
    if tip_stiffnesses is None:
        stiffnesses = []
        fb_prev: FlexbeamSolution | None = None
        for k in range(n):
            use_prev = fb_prev is not None and bool(step[k] < apart[k])
            fb_prev = solve_tip_pose(
                rotor.flexbeam,
                q[k, TRANSLATION].copy(),
                np.ascontiguousarray(C_el[k, 0].real),
                guess=fb_prev if use_prev else eq.flexbeam[nearest[k]],
                steps=cfg.solver.flexbeam_steps,
                tol=tol_flexbeam,
                max_iter=cfg.solver.max_iterations,
            )
            stiffnesses.append(tip_stiffness(fb_prev))
        tip_stiffnesses = np.array(stiffnesses)
    # every azimuth at once: M = -T^T dL/dq'', C = -T^T dL/dq' (+ C_fb),
    # K = T^T (K_tip T - dL/dq)
    dL = L.imag.transpose(0, 2, 1) / _H  # (n, 6, 18)
    T = np.tile(np.eye(_N), (n, 1, 1))
    T[:, ROTATION, ROTATION] = Hm[:, 0].real
    TT = T.transpose(0, 2, 1)
    TdL = TT @ dL
    K_T = tip_stiffnesses @ T
    M = -TdL[:, :, 2 * _N :]
    C = -TdL[:, :, _N : 2 * _N]
    K = TT @ K_T - TdL[:, :, :_N]
    if beta > 0.0:
        C = C + beta * (TT @ K_T)  # beta_s T^T K_tip T, as linearize.flexbeam_damping
    return [
        LinearSystem(M=M[k], C=C[k], K=K[k], dofs=BLADE_DOFS, frame="rotating", rotor_speed=Omega)
        for k in range(n)
    ]


def forward_flight_modes(
    rotor: RotorModel, eq: PeriodicEquilibrium, *, rtol: float = 1e-10
) -> tuple[Modes, int, float]:
    r"""Return the Floquet modes of the blade about its periodic equilibrium.

    Parameters
    ----------
    rotor
        The rotor model.
    eq
        The periodic equilibrium.
    rtol
        Accepted change of the exponents, relative to the largest, when Hill's
        truncation grows by 2 [-].

    Returns
    -------
    modes, harmonics, change
        The modes (Floquet exponents ``s = -sigma + i omega`` [1/s], ``omega >= 0`` the
        frequency of the eigenvector's dominant rotating-frame harmonic, one mode per
        conjugate pair), Hill's truncation and the exponents' last change.

    Notes
    -----
    Hill's method (:func:`bearingless.linear.floquet_hill`) on the exact periodic
    :func:`periodic_linearization`, with the participation weights of the hover
    modes (translations over the flexbeam length). The names are the hover modes'
    (:func:`bearingless.analysis.hub_fixed_modes`, ``docs/theory.md`` 10.1): the kinetic
    energy of the dominant harmonic's eigenvector split into the rigid blade's motions
    at the mean pose (:func:`bearingless.rotor.motion_energy`), named by
    :func:`bearingless.rotor.name_blade_modes`.
    """
    length = rotor.flexbeam.length
    weights = np.array([1.0 / length**2] * 3 + [1.0] * 3)
    result = floquet_hill(
        PeriodicLinearization.at_hill_azimuths(rotor, eq),
        rotor.blade.rotor_speed,
        BLADE_DOFS,
        weights=weights,
        labels=BLADE_MODE_LABELS,
        rtol=rtol,
        max_harmonics=HILL_MAX_HARMONICS,
    )
    modes = result.modes
    mean_q = eq.harmonics()[0]
    blade_pitch = rotor.control.system.blade_pitch(eq.collective_input)
    E = motion_energy(rotor.blade, mean_q, None if blade_pitch is None else float(blade_pitch))
    labelled = name_blade_modes(modes, E)
    return labelled, result.harmonics, result.change
