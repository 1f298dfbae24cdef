r"""Air resonance in forward flight: the rotor-body system about the periodic trim.

Issue #17, ``docs/theory.md`` section 16.6. The aircraft flies at the advance ratio
:math:`\mu` with the shaft tilted forward by :math:`\alpha_s`, free in roll and pitch
as in hover air resonance ([H79] "Helicopter Aeromechanical Stability").

**Trim** (:func:`solve_air_resonance_trim`). Identical blades fly the same periodic
orbit shifted in azimuth, :math:`q_k(\psi) = q(\psi + 2\pi(k-1)/b)`, with the body at
rest in its trim attitude: :math:`q` is the hub-fixed periodic equilibrium of
:func:`bearingless.hub_fixed.solve_periodic_equilibrium` in the flight hub motion of
:func:`bearingless.hub_fixed.flight_hub` (cyclic to zero mean hub moments,
``flight.trim = "zero_moment"``, or fixed), its collective to the coupled case's
target :func:`bearingless.coupled.trim_target`, the mean thrust equal to the weight.
The hub-fixed solver targets the mean :math:`\theta_{0.75}`; the thrust target is a
secant iteration on that pitch around it, started from the hover equilibrium's pitch
and slope (Eq. 16.20).

**Linearization** (:func:`orbit_rotating_frame_systems`). About the orbit the
rotating-frame ``M, C, K`` of the b blades on the moving hub, the body and the
anti-torque are those of :mod:`bearingless.coupled.rotating`, with each blade at its
own point of the orbit: its state :math:`q(\psi_k), \Omega q'(\psi_k), \Omega^2
q''(\psi_k)` from the orbit's Fourier series, its control input :math:`c(\psi_k)` and
its own flexbeam tangent stiffness, and the hub motion of the body perturbation
:math:`z` superposed on the steady flight. With the trim attitude as reference frame
(it moves at a constant velocity, so it is inertial) the body-frame flight velocity
and gravity are

.. math:: v_0 = V(-\cos\alpha_s, 0, \sin\alpha_s), \qquad
          g_0 = g(-\sin\alpha_s, 0, -\cos\alpha_s), \qquad
          v = C^T v_0 + v_z, \quad g_b = C^T g_0,

(Eq. 16.21; at :math:`z = 0` in blade-``k`` hub components they are
:func:`~bearingless.hub_fixed.flight_hub` at :math:`\psi_k`), ``C`` the body
orientation of :mod:`bearingless.coupled.fuselage`, :math:`v_z` the hub velocity of the
body motion. The anti-torque moment reacts the mean rotor torque of the orbit. The
exact derivatives are complex steps of the exact loads, as in hover; the inflow is
frozen (``aero.inflow`` "momentum" or a number). The matrices have every harmonic of
the orbit, so they are evaluated at the azimuths Hill's method samples (64, each
blade at its own of them), not rebuilt from a few samples as in hover.

**Floquet analysis** (:func:`forward_flight_air_resonance`). The rotating-frame
system goes to multiblade coordinates at each azimuth
(:func:`bearingless.coupled.to_fixed_frame`, a periodic change of coordinates: the
Floquet exponents stay, modulo :math:`i\Omega k`), then to Hill's method
(:func:`bearingless.linear.floquet_hill`); each exponent is reported at the frequency
of its dominant fixed-frame harmonic and named by
:func:`bearingless.coupled.fixed_frame_labels` with the kinetic-energy matrices of the
blade at the orbit's mean pose.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..config import replace_key
from ..errors import ConvergenceError
from ..flexbeam import solve_tip_pose, tip_stiffness
from ..frames import angular_velocity_matrix
from ..hub_fixed import (
    LinearSystem,
    PeriodicEquilibrium,
    RotorModel,
    Target,
    blade_loads,
    flexbeam_damping,
    solve_equilibrium,
    solve_periodic_equilibrium,
)
from ..linear import HillResult, floquet_hill
from ..rotor import (
    BLADE_DOFS,
    INFLOW_DOFS,
    ROTATION,
    TRANSLATION,
    HubMotion,
    condense,
    inflow_field,
    motion_energy,
    pitt_peters_forward_flight,
    rotor_loading,
)
from .fuselage import body_loads, body_motion
from .model import RotorBodyModel, trim_target
from .multiblade import multiblade_names, to_fixed_frame
from .rotating import _body_rows_of_blade, _body_steps, _body_work, _load_steps
from .stability import _weights, fixed_frame_labels

__all__ = [
    "ForwardFlightAirResonance",
    "forward_flight_air_resonance",
    "orbit_rotating_frame_systems",
    "solve_air_resonance_trim",
]

Array = NDArray[Any]
_H = 1e-30  # complex step
_NQ = len(BLADE_DOFS)
#: azimuth samples of Hill's method (:func:`bearingless.linear.floquet_hill`): the
#: blade blocks are computed once at these azimuths and every blade offset [-]
_HILL_SAMPLES = 64
#: accepted mismatch of the mean thrust and its target, relative [-]
THRUST_TOLERANCE = 1e-10
_THRUST_ITERATIONS = 12
#: largest truncation of Hill's method: air-resonance-IIA needs 11 harmonics at
#: mu = 0.3 and 17 at 0.4 (the reverse-flow kink's harmonics decay slowly); with the
#: even-harmonic block of four blades (linear/hill.py) H = 17 costs 1 s [-]
_HILL_MAX_HARMONICS = 23
#: Hill's tolerance with inflow states: the QZ of the singular leading matrix leaves
#: round-off of 2.5e-10 between truncations (docs/theory.md 16.7) [-]
_INFLOW_RTOL = 1e-9


@dataclass(frozen=True, slots=True)
class ForwardFlightAirResonance:
    """Floquet analysis of the rotor-body system about its periodic trim."""

    orbit: PeriodicEquilibrium  #: the blade's periodic equilibrium; target the thrust
    hill: HillResult  #: exponents and labelled modes in multiblade coordinates
    thrust_iterations: int  #: periodic solves of the thrust trim [-]
    torque: float  #: mean rotor torque that the anti-torque moment reacts [N m]


def _replace_target(
    rotor: RotorModel, theta: float, start: Any, orbit: PeriodicEquilibrium | None = None
) -> tuple[PeriodicEquilibrium, RotorModel]:
    """Return the periodic equilibrium at the mean pitch ``theta`` and its rotor model.

    Started from the hover equilibrium ``start``, or from a neighbouring ``orbit``.
    """
    cfg = replace_key(rotor.cfg, "analysis.pitch", float(theta))
    at = RotorModel.from_config(cfg)
    return solve_periodic_equilibrium(at, start=start, orbit=orbit), at


def solve_air_resonance_trim(
    model: RotorBodyModel, *, guess: PeriodicEquilibrium | None = None
) -> tuple[PeriodicEquilibrium, int]:
    r"""Return the periodic trim of the rotor in forward flight, thrust to the weight.

    Parameters
    ----------
    model
        The rotor-body model (identical blades); its configuration's ``[flight]``
        is the flight state, :func:`bearingless.coupled.trim_target` the target.
    guess
        The trim at a neighbouring configuration (a sweep's previous point): the
        secant starts from its mean pitch and the periodic solve from its orbit.

    Returns
    -------
    PeriodicEquilibrium, int
        The blade's periodic equilibrium (every blade flies it shifted by
        :math:`2\pi/b`), its ``target`` the thrust target; and the number of
        periodic solves.

    Raises
    ------
    ConvergenceError
        When the thrust does not reach its target to :data:`THRUST_TOLERANCE` in 12
        periodic solves (or a periodic solve fails).

    Notes
    -----
    The secant iteration on the mean :math:`\theta_{0.75}` of the hub-fixed solver
    (Eq. 16.20): the first step from the hover trim's pitch with the hover slope
    :math:`dT/d\theta_{0.75}` (two hover equilibria), then secants; each periodic
    solve starts from the previous one's orbit (the same solution in fewer Newton
    iterations). With ``guess`` the first pitch is the guess's. In vacuum the target is
    the pitch itself, one solve.
    """
    rotor = model.rotor
    target = trim_target(rotor.cfg)
    if target.kind == "pitch":
        orbit, _ = _replace_target(rotor, target.value, None)
        return orbit, 1
    hover = solve_equilibrium(rotor, target)
    theta0 = hover.pitch_075
    step = 1e-4
    nudged = solve_equilibrium(rotor, Target.pitch(theta0 + step), guess=hover)
    slope = (nudged.thrust - hover.thrust) / step
    weight = target.value
    tol = THRUST_TOLERANCE * max(abs(weight), 1.0)
    if guess is not None:
        theta0 = guess.pitch_075
    orbit, _ = _replace_target(rotor, theta0, hover, guess)
    theta, thrust = theta0, orbit.thrust
    for iteration in range(1, _THRUST_ITERATIONS + 1):
        if abs(thrust - weight) <= tol:
            return dataclasses.replace(orbit, target=target), iteration
        theta_new = theta + (weight - thrust) / slope
        orbit, _ = _replace_target(rotor, theta_new, None, orbit)
        if theta_new != theta:
            slope = (orbit.thrust - thrust) / (theta_new - theta) or slope
        theta, thrust = theta_new, orbit.thrust
    raise ConvergenceError(
        f"air resonance in forward flight: mean thrust {thrust:.6g} N did not reach the "
        f"target {weight:.6g} N in {_THRUST_ITERATIONS} periodic solves (mu = "
        f"{orbit.advance_ratio:.4g}, theta_0.75 = {theta:.5g} rad)"
    )


def _flight_vectors(model: RotorBodyModel, orbit: PeriodicEquilibrium) -> tuple[Array, Array]:
    """Return the flight velocity and gravity in the trim body frame (Eq. 16.21)."""
    blade = model.rotor.blade
    a = orbit.shaft_angle
    speed = orbit.advance_ratio * blade.rotor_speed * blade.radius / math.cos(a)
    v0 = speed * np.array([-math.cos(a), 0.0, math.sin(a)])
    g0 = model.body.gravity * np.array([-math.sin(a), 0.0, -math.cos(a)])
    return v0, g0


def _flight_hub_motion(
    model: RotorBodyModel, psi_k: Array, z: Array, zd: Array, zdd: Array, v0: Array, g0: Array
) -> tuple[Any, HubMotion, Array, Array]:
    """Return ``model.hub_motion`` with the steady flight superposed (Eq. 16.21)."""
    motion, hub, R, V = model.hub_motion(psi_k, z, zd, zdd)
    Rt = np.swapaxes(R, 1, 2)
    Ct = np.swapaxes(motion.C, 1, 2)
    v_body = Ct @ v0
    g_body = Ct @ g0
    hub = dataclasses.replace(
        hub,
        velocity=hub.velocity + (Rt @ v_body[:, :, None])[:, :, 0],
        gravity=(Rt @ g_body[:, :, None])[:, :, 0],
    )
    return motion, hub, R, V


@dataclass(frozen=True, slots=True)
class _Blocks:
    """Each blade azimuth's rotating-frame rows: blade-blade, blade-body, body-blade."""

    azimuths: Array  #: blade azimuths [rad], (n,)
    K: Array  #: (n, 6, 6) blade rows on the blade coordinates
    C: Array
    M: Array
    Kz: Array  #: (n, 6, 4) blade rows on the body coordinates
    Cz: Array
    Mz: Array
    dQ: Array  #: (n, 4, 30) derivatives of the body's generalized force of the blade
    torque: Array  #: (n,) the blade's moment on the hub about the shaft [N m]


def _blade_blocks(model: RotorBodyModel, orbit: PeriodicEquilibrium, azimuths: Array) -> _Blocks:
    """Complex-step rows of blades at the azimuths ``azimuths``, each on its orbit point."""
    rotor = model.rotor
    cfg = rotor.cfg
    Omega = rotor.blade.rotor_speed
    a = np.asarray(azimuths, dtype=float)
    nk, n = a.size, 30
    q0, qd0, qdd0 = orbit.orbit(a, Omega)
    dq, dqd, dqdd, z, zd, zdd = _load_steps(n)

    def tile(x: Array) -> Array:
        return np.tile(x, (nk, 1))

    psi_k = np.repeat(a, n)
    v0, g0 = _flight_vectors(model, orbit)
    motion, hub, R, V = _flight_hub_motion(model, psi_k, tile(z), tile(zd), tile(zdd), v0, g0)
    loads = blade_loads(
        rotor,
        np.repeat(q0, n, axis=0) + tile(dq),
        np.repeat(qd0, n, axis=0) + tile(dqd),
        np.repeat(qdd0, n, axis=0) + tile(dqdd),
        np.repeat(orbit.control_inputs(a), n),
        orbit.induced_inflow_ratio,
        hub,
        orbit.inflow_gradients(psi_k),
        control_rates=orbit.control_rates(psi_k, Omega),
    )
    L = np.concatenate([loads.force, loads.moment], axis=1).imag / _H
    dL = np.swapaxes(L.reshape(nk, n, 6), 1, 2)
    dQ, M_hub = _body_work(loads, R, V, motion.W, nk, n)
    torque = M_hub.real.reshape(nk, n, 3)[:, 0, 2]
    C_el = loads.pose.C_el.reshape(nk, n, 3, 3)[:, 0].real
    beta = cfg.flexbeam.damping_coefficient
    blade = rotor.blade
    F0 = max(blade.mass * blade.radius * Omega**2, blade.mass * blade.gravity, 1e-300)
    EA = max(
        [rotor.flexbeam.axial_stiffness] + [s.axial_stiffness for s in rotor.flexbeam.sections]
    )
    tol = max(0.1 * cfg.solver.tolerance * F0 / EA, 1e-15)
    nearest = np.rint(a / (2.0 * np.pi) * orbit.azimuths.size).astype(int) % orbit.azimuths.size
    out = {k: np.empty((nk, 6, 6)) for k in ("K", "C", "M")}
    outz = {k: np.empty((nk, 6, 4)) for k in ("Kz", "Cz", "Mz")}
    for j in range(nk):
        fb = solve_tip_pose(
            rotor.flexbeam,
            q0[j, TRANSLATION].copy(),
            np.ascontiguousarray(C_el[j]),
            guess=orbit.flexbeam[nearest[j]],
            steps=cfg.solver.flexbeam_steps,
            tol=tol,
            max_iter=cfg.solver.max_iterations,
        )
        K_tip = tip_stiffness(fb)
        T = np.eye(6)
        T[3:, 3:] = angular_velocity_matrix(*q0[j, ROTATION])
        d = dL[j]
        out["K"][j] = T.T @ (K_tip @ T - d[:, 0:6])
        out["C"][j] = -T.T @ d[:, 6:12]
        if beta > 0.0:
            out["C"][j] += flexbeam_damping(beta, K_tip, T)
        out["M"][j] = -T.T @ d[:, 12:18]
        outz["Kz"][j] = -T.T @ d[:, 18:22]
        outz["Cz"][j] = -T.T @ d[:, 22:26]
        outz["Mz"][j] = -T.T @ d[:, 26:30]
    return _Blocks(azimuths=a, dQ=dQ, torque=torque, **out, **outz)


def _flight_body_rows(model: RotorBodyModel, orbit: PeriodicEquilibrium, torque: float) -> Array:
    """Return the body's own and the anti-torque's derivatives (4, 12) in flight gravity."""
    _, g0 = _flight_vectors(model, orbit)
    z, zd, zdd = _body_steps()
    motion = body_motion(model.body, z, zd, zdd)
    Ct = np.swapaxes(motion.C, 1, 2)
    motion = dataclasses.replace(motion, gravity=Ct @ g0)
    Q = body_loads(model.body, motion, z, zd)
    Q_torque = np.einsum("nij,i->nj", motion.W, np.array([0.0, 0.0, -torque]))
    Q = Q + Q_torque  # the anti-torque depends on the attitude only
    out: Array = Q.imag.T / _H
    return out


def _mean_torque(model: RotorBodyModel, orbit: PeriodicEquilibrium) -> float:
    """Return the mean rotor torque of the b blades over the orbit [N m]."""
    blocks = _blade_blocks(model, orbit, orbit.azimuths)
    return model.b * float(np.mean(blocks.torque))


def _assemble(
    model: RotorBodyModel, lookup: Callable[[float], int], blocks: _Blocks, dB: Array, psi: float
) -> tuple[Array, Array, Array]:
    """Return the rotating-frame ``M, C, K`` at blade-1 azimuth ``psi`` from the blocks."""
    b, nq = model.b, _NQ
    n_all = nq * b + 4
    M, C, K = (np.zeros((n_all, n_all)) for _ in range(3))
    body = slice(nq * b, nq * b + 4)
    for k in range(b):
        j = lookup(psi + 2.0 * np.pi * k / b)
        rows = slice(nq * k, nq * (k + 1))
        K[rows, rows] = blocks.K[j]
        C[rows, rows] = blocks.C[j]
        M[rows, rows] = blocks.M[j]
        K[rows, body] = blocks.Kz[j]
        C[rows, body] = blocks.Cz[j]
        M[rows, body] = blocks.Mz[j]
        _body_rows_of_blade(M, C, K, rows, body, blocks.dQ[j])
    K[body, body] -= dB[:, 0:4]
    C[body, body] -= dB[:, 4:8]
    M[body, body] -= dB[:, 8:12]
    keep = np.r_[np.arange(nq * b), nq * b + model.body.active]
    ix = np.ix_(keep, keep)
    return M[ix], C[ix], K[ix]


def orbit_rotating_frame_systems(
    model: RotorBodyModel,
    orbit: PeriodicEquilibrium,
    psis: Sequence[float] | None = None,
    torque: float | None = None,
) -> Callable[[float], tuple[Array, Array, Array]]:
    r"""Return ``psi -> (M, C, K)``, the rotating-frame system about the periodic trim.

    Parameters
    ----------
    model
        The rotor-body model, identical blades, no inflow states.
    orbit
        The blade's periodic equilibrium (:func:`solve_air_resonance_trim`).
    psis
        Blade-1 azimuths [rad] to prepare in one batched evaluation (default: the 64
        of Hill's method); any other azimuth is computed when asked.
    torque
        The anti-torque's steady moment [N m] (default: the orbit's mean rotor torque).

    Returns
    -------
    callable
        ``psi [rad] -> (M, C, K)`` of size ``6 b + n_body``, coordinates
        :attr:`RotorBodyModel.dofs`: blade ``k`` on the orbit at
        :math:`\psi + 2\pi(k-1)/b`, the body free about its trim attitude (module
        docstring, Eq. 16.21).
    """
    b = model.b
    azimuths, index = _blade_azimuths(psis, b)
    blocks = _blade_blocks(model, orbit, azimuths)
    T_mean = _mean_torque(model, orbit) if torque is None else torque
    dB = _flight_body_rows(model, orbit, T_mean)

    def system(psi: float) -> tuple[Array, Array, Array]:
        need, need_keys = _blades_at(psi, b)
        if all(k in index for k in need_keys):
            return _assemble(model, lambda x: index[_key(x)], blocks, dB, psi)
        extra = _blade_blocks(model, orbit, need)
        local = {k: i for i, k in enumerate(need_keys)}
        return _assemble(model, lambda x: local[_key(x)], extra, dB, psi)

    return system


def _key(x: float) -> int:
    """Return the key of a blade azimuth [rad]: nanoradians, modulo one revolution."""
    return int(np.round(np.mod(x, 2 * np.pi) * 1e9))


def _blades_at(psi: float, b: int) -> tuple[Array, list[int]]:
    """Return the azimuths of the b blades at rotor azimuth ``psi`` and their keys."""
    need = np.mod(psi + 2.0 * np.pi * np.arange(b) / b, 2 * np.pi)
    return need, [int(k) for k in np.round(need * 1e9).astype(np.int64)]


def _blade_azimuths(psis: Sequence[float] | None, b: int) -> tuple[Array, dict[int, int]]:
    """Return the distinct blade azimuths at the rotor azimuths ``psis`` and their index.

    ``psis`` default to Hill's samples; the index maps a blade azimuth's key
    (:func:`_key`) to its row in the azimuths.
    """
    first_psis = (
        2.0 * np.pi * np.arange(_HILL_SAMPLES) / _HILL_SAMPLES
        if psis is None
        else np.asarray(psis, dtype=float)
    )
    grid = np.mod(np.add.outer(first_psis, 2.0 * np.pi * np.arange(b) / b), 2 * np.pi)
    keys = np.round(grid.ravel() * 1e9).astype(np.int64)
    unique, first = np.unique(keys, return_index=True)
    return grid.ravel()[first], {int(k): i for i, k in enumerate(unique)}


def forward_flight_air_resonance(
    model: RotorBodyModel, *, rtol: float = 1e-10, guess: PeriodicEquilibrium | None = None
) -> ForwardFlightAirResonance:
    r"""Return the Floquet analysis of air resonance in forward flight.

    Parameters
    ----------
    model
        The rotor-body model: identical blades, ``aero.inflow`` "momentum" or a
        number, ``flight.advance_ratio > 0``.
    rtol
        Accepted change of the exponents, relative to the largest, when Hill's
        truncation grows by 2 [-].
    guess
        The trim at a neighbouring configuration, the start of the trim
        (:func:`solve_air_resonance_trim`).

    Returns
    -------
    ForwardFlightAirResonance
        The periodic trim, the Floquet exponents and labelled modes in multiblade and
        body coordinates (one per conjugate pair, each at the frequency of its
        dominant fixed-frame harmonic), the thrust-trim solves and the mean torque.

    Notes
    -----
    Module docstring: the trim (:func:`solve_air_resonance_trim`), the exact
    rotating-frame system at the 64 azimuths of Hill's method
    (:func:`orbit_rotating_frame_systems`), the multiblade transform at each, Hill's
    method with the participation weights of the hover analysis; names from
    :func:`fixed_frame_labels` with the kinetic energy at the orbit's mean pose.
    """
    orbit, solves = solve_air_resonance_trim(model, guess=guess)
    Omega = model.rotor.blade.rotor_speed
    nb = model.n_fixed
    torque = _mean_torque(model, orbit)
    # with inflow states docs/theory.md 16.7
    states = model.inflow.has_states
    build = orbit_inflow_systems if states else orbit_rotating_frame_systems
    rotating = build(model, orbit, torque=torque)
    rtol = max(rtol, _INFLOW_RTOL) if states else rtol
    all_dofs = multiblade_names(BLADE_DOFS, model.b) + model.body.dofs + model.inflow_dofs
    quasi_static = model.inflow.kind == "quasi_static"

    def fixed(psi: float) -> tuple[Array, Array, Array]:
        out = to_fixed_frame(*rotating(psi), psi, Omega, _NQ, nb)
        return _condensed(*out, all_dofs) if quasi_static else out

    first = () if quasi_static else model.inflow_dofs
    dofs = multiblade_names(BLADE_DOFS, model.b) + model.body.dofs + first
    weights = _weights(model, rotating(0.0)[0], dofs)
    result = floquet_hill(
        fixed,
        Omega,
        dofs,
        weights=weights,
        rtol=rtol,
        first_order=first,
        max_harmonics=_HILL_MAX_HARMONICS,
    )
    mean_q = orbit.harmonics()[0]
    pitch = model.rotor.control.system.blade_pitch(orbit.collective_input)
    energy = motion_energy(model.rotor.blade, mean_q, None if pitch is None else float(pitch))
    labelled = fixed_frame_labels(result.modes, model.b, energy)
    return ForwardFlightAirResonance(
        orbit=orbit,
        hill=dataclasses.replace(result, modes=labelled),
        thrust_iterations=solves,
        torque=torque,
    )


# ------------------------------------------------------------ inflow states (#17)
#: rows of one blade azimuth's inflow batch: q, q' (6 each), z, z' (4 each), nu (3)
_INFLOW_ROWS = 23


@dataclass(frozen=True, slots=True)
class _InflowBlocks:
    """Each blade azimuth's inflow couplings (``docs/theory.md`` 16.7)."""

    K_blade: Array  #: (n, 6, 3) blade rows on nu: -T^T dL_b/dnu
    dQ: Array  #: (n, 4, 3) the body's generalized force of the blade on nu
    dl: Array  #: (n, 3, 23) the blade's inflow loading on q, q', z, z', nu


def _inflow_blocks(
    model: RotorBodyModel, orbit: PeriodicEquilibrium, azimuths: Array
) -> _InflowBlocks:
    """Complex-step inflow couplings of blades at ``azimuths``, each on its orbit point."""
    rotor = model.rotor
    Omega = rotor.blade.rotor_speed
    a = np.asarray(azimuths, dtype=float)
    nk, n = a.size, _INFLOW_ROWS
    q0, qd0, qdd0 = orbit.orbit(a, Omega)
    steps = 1j * _H * np.eye(n)
    dq, dqd, z, zd, nu = (
        steps[:, 0:6],
        steps[:, 6:12],
        steps[:, 12:16],
        steps[:, 16:20],
        steps[:, 20:23],
    )

    def tile(x: Array) -> Array:
        return np.tile(x, (nk, 1))

    psi_k = np.repeat(a, n)
    v0, g0 = _flight_vectors(model, orbit)
    zero = np.zeros((nk * n, 4))
    motion, hub, R, V = _flight_hub_motion(model, psi_k, tile(z), tile(zd), zero, v0, g0)
    d_lam, gradient = inflow_field(psi_k, tile(nu))
    steady = orbit.inflow_gradients(psi_k)  # Drees' steady inflow, or None (uniform)
    if steady is not None:
        gradient = gradient + steady
    loads = blade_loads(
        rotor,
        np.repeat(q0, n, axis=0) + tile(dq),
        np.repeat(qd0, n, axis=0) + tile(dqd),
        np.repeat(qdd0, n, axis=0),
        np.repeat(orbit.control_inputs(a), n),
        orbit.induced_inflow_ratio + d_lam,
        hub,
        inflow_gradient=gradient,
        control_rates=orbit.control_rates(psi_k, Omega),
    )
    L = np.concatenate([loads.force, loads.moment], axis=1).imag / _H
    dL = np.swapaxes(L.reshape(nk, n, 6), 1, 2)
    dQ, _ = _body_work(loads, R, V, motion.W, nk, n)
    ell = rotor_loading(loads, rotor.blade.radius, psi_k)
    dl = np.swapaxes((ell.imag / _H).reshape(nk, n, 3), 1, 2)
    K_blade = np.empty((nk, 6, 3))
    for j in range(nk):
        T = np.eye(6)
        T[3:, 3:] = angular_velocity_matrix(*q0[j, ROTATION])
        K_blade[j] = -T.T @ dL[j][:, 20:23]
    return _InflowBlocks(K_blade=K_blade, dQ=dQ[:, :, 20:23], dl=dl)


def forward_flight_inflow_gain(model: RotorBodyModel, orbit: PeriodicEquilibrium) -> Array:
    r"""Return Pitt and Peters' forward-flight gain :math:`V L^{-1}` of the orbit [-].

    Parameters
    ----------
    model
        The rotor-body model (its inflow model's apparent masses).
    orbit
        The periodic trim (advance ratio, total and induced inflow ratios).

    Returns
    -------
    ndarray, shape (3, 3)
        :math:`V L^{-1}` of :func:`bearingless.rotor.pitt_peters_forward_flight`, the
        states :math:`(\nu_0, \nu_c, \nu_s)`; the skewed wake couples :math:`\nu_0` with
        :math:`\nu_c`; at :math:`\mu = 0` the hover ``diag(4 lambda, lambda, lambda)``.
    """
    _, L, V = pitt_peters_forward_flight(
        orbit.advance_ratio,
        orbit.inflow_ratio,
        orbit.induced_inflow_ratio,
        model.inflow.apparent_mass,
    )
    gain: Array = V * np.linalg.inv(L)
    return gain


def orbit_inflow_systems(
    model: RotorBodyModel,
    orbit: PeriodicEquilibrium,
    psis: Sequence[float] | None = None,
    torque: float | None = None,
) -> Callable[[float], tuple[Array, Array, Array]]:
    r"""Return ``psi -> (M, C, K)``, the rotating-frame system with the inflow states.

    Parameters
    ----------
    model
        The rotor-body model, identical blades, inflow "quasi_static" or "dynamic".
    orbit
        The blade's periodic equilibrium (:func:`solve_air_resonance_trim`).
    psis
        Blade-1 azimuths [rad] to prepare in one batch (default: Hill's 64).
    torque
        The anti-torque's steady moment [N m] (default: the orbit's mean torque).

    Returns
    -------
    callable
        ``psi [rad] -> (M, C, K)`` of size ``6 b + n_body + 3``, coordinates
        :attr:`RotorBodyModel.dofs`: :func:`orbit_rotating_frame_systems` with the rows
        and columns of ``nu_0, nu_c, nu_s`` (first order, not condensed).

    Notes
    -----
    As the hover :func:`bearingless.coupled.rotating_frame_systems` (``docs/theory.md``
    section 15), with each blade at its own point of the orbit and the forward-flight
    gain: the inflow rows :math:`(S R M/\Omega)\dot\nu + S R\,V L^{-1}\nu - \sum_k
    \ell_k = 0`, :math:`\ell_k = (R T, -M_Y, M_X)` of blade ``k``
    (:func:`bearingless.rotor.rotor_loading`) differentiated in its coordinates and
    rates, the body's and :math:`\nu` (the airloads at the orbit's acceleration: the
    perturbed accelerations do not drive the inflow), and the blade and body rows gain
    :math:`-\partial Q/\partial\nu` through the airloads (:func:`inflow_field`).
    """
    base = orbit_rotating_frame_systems(model, orbit, psis, torque)
    b = model.b
    azimuths, index = _blade_azimuths(psis, b)
    blocks = _inflow_blocks(model, orbit, azimuths)
    inflow = model.inflow
    SR = inflow.load_scale
    G = SR * forward_flight_inflow_gain(model, orbit)
    rate = np.diag(SR * inflow.apparent_mass / inflow.rotor_speed)
    active = model.body.active
    n0 = _NQ * b + active.size
    body = slice(_NQ * b, n0)
    nu = slice(n0, n0 + 3)
    zq = np.r_[12 + active]
    zr = np.r_[16 + active]

    def system(psi: float) -> tuple[Array, Array, Array]:
        M0, C0, K0 = base(psi)
        need, need_keys = _blades_at(psi, b)
        if all(k in index for k in need_keys):
            rows_of, blk = [index[k] for k in need_keys], blocks
        else:
            rows_of, blk = list(range(b)), _inflow_blocks(model, orbit, need)
        M, C, K = (np.zeros((n0 + 3, n0 + 3)) for _ in range(3))
        M[:n0, :n0], C[:n0, :n0], K[:n0, :n0] = M0, C0, K0
        for k, j in enumerate(rows_of):
            rows = slice(_NQ * k, _NQ * (k + 1))
            dl = blk.dl[j]
            K[rows, nu] = blk.K_blade[j]
            K[body, nu] -= blk.dQ[j][active]
            K[nu, rows] = -dl[:, 0:6]
            C[nu, rows] = -dl[:, 6:12]
            K[nu, body] -= dl[:, zq]
            C[nu, body] -= dl[:, zr]
            K[nu, nu] -= dl[:, 20:23]
        K[nu, nu] += G
        C[nu, nu] += rate
        return M, C, K

    return system


def _condensed(M: Array, C: Array, K: Array, dofs: tuple[str, ...]) -> tuple[Array, Array, Array]:
    """Return ``M, C, K`` with the inflow states condensed statically (quasi-static)."""
    system = LinearSystem(
        M=M, C=C, K=K, dofs=dofs, frame="fixed", rotor_speed=1.0, first_order=INFLOW_DOFS
    )
    out = condense(system, INFLOW_DOFS)
    return out.M, out.C, out.K
