r"""The exact nonlinear residual of the simulated rotor, batched.

The simulated system and its state are those of :mod:`bearingless.simulate.system`, the
flexbeam loads those of :mod:`bearingless.simulate.flexbeams`; ``docs/simulation.md``
("What is integrated") describes the equations. The residual is that of
:func:`bearingless.coupled.model.equations_of_motion`
-- blade ``k``: :math:`T_k^T (L_{b,k} - L_{fb,k})`; body: the virtual work of the blades'
external loads plus the body's own inertia, weight, landing gear and anti-torque --
evaluated for a batch of rows at once so that complex-step derivatives along many
directions (accelerations for the mass matrix; coordinates and rates for the
Jacobian) cost one call of :func:`bearingless.hub_fixed.equilibrium.blade_loads` per group of
identical blades. The flexbeam enters the rows of a complex step through its exact
tangent, :math:`L_{fb}(q + i h e) = L_{fb}(q) + i h K_{tip} T e`, and its structural
damping :math:`\beta_s G(q)\dot q` (:math:`G = K_{tip} T`) through :math:`G` in the
rates and :func:`bearingless.simulate.flexbeams.damping_tangents` in the coordinates.

With dynamic inflow (``aero.inflow = "dynamic"``) the residual gains the rows of the
nonlinear hover Pitt-Peters equations (:func:`inflow_residual`), whose states
:math:`\nu` enter the blades' airloads through :func:`bearingless.rotor.inflow.inflow_field`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..coupled import body_loads, body_motion, hub_motion
from ..flexbeam import FlexbeamSolution
from ..frames import cross
from ..hub_fixed import RotorModel, blade_loads, flight_hub
from ..rotor import inflow_field, rotor_loading
from .flexbeams import (
    Flexbeams,
    damping_coefficients,
    damping_tangents,
    flexbeams_at_pose,
    solve_flexbeams,
    t_matrix,
)
from .system import SimulationModel, State, make_state

__all__ = [
    "accelerations",
    "derivatives",
    "inflow_rate_factor",
    "inflow_residual",
    "mass_matrix",
    "momentum_loading",
    "residual",
]

Array = NDArray[Any]

_H = 1e-30  # complex step: derivatives exact to round-off
#: Coordinate kinds of a blade; the others (``z, zd, zdd``) are the body's, ``nu`` the
#: inflow states'.
_BLADE_KINDS = ("q", "qd", "qdd")
#: A complex-step direction: the kind (``"q"``, ``"zd"``, ...), the index within the
#: kind's vector and the column of the derivative.
Direction = tuple[str, int, int]
#: A blade's complex rows by kind, its flexbeam load on each row, each row's azimuth.
Batch = tuple[dict[str, Array], Array, Array]


# --------------------------------------------------------------------------- loads


def _blade_rows(
    model: SimulationModel,
    rotor: RotorModel,
    psi_k: Array,
    q: Array,
    qd: Array,
    qdd: Array,
    z: Array,
    zd: Array,
    zdd: Array,
    L_fb: Array,
    nu: Array | None,
) -> tuple[Array, Array, Array | None]:
    """Return the blade residual, the blade's body work and its inflow loading.

    ``T^T (L_b - L_fb)`` (n, 6), (n, 4) and (n, 3) (``None`` without inflow states).

    Every argument has a leading batch axis ``n`` (complex rows for complex-step
    derivatives); ``L_fb`` is the flexbeam load of each row, ``nu`` (n, 3) the inflow
    states of each row or ``None`` for frozen inflow.
    """
    eq = model.equilibrium
    motion, hub, R, V = hub_motion(model.body, model.rotor_speed, psi_k, z, zd, zdd)
    if model.flight is not None:
        # forward flight of the hub-fixed blade: the hub of flight_hub at psi_k, the
        # periodic equilibrium's control input c(psi_k) and its (frozen) inflow
        fl = model.flight
        psi_real = np.asarray(psi_k).real
        hub = flight_hub(rotor, fl.advance_ratio, fl.shaft_angle, psi_real)
        loads = blade_loads(
            rotor, q, qd, qdd, fl.control_inputs(psi_real), fl.induced_inflow_ratio, hub,
            fl.inflow_gradients(psi_real),
            control_rates=fl.control_rates(psi_real, rotor.blade.rotor_speed),
        )  # fmt: skip
    elif nu is None:
        loads = blade_loads(rotor, q, qd, qdd, eq.control_input, eq.inflow_ratio, hub)
    else:
        d_lam, gradient = inflow_field(psi_k, nu)
        loads = blade_loads(
            rotor, q, qd, qdd, eq.control_input, eq.inflow_ratio + d_lam, hub,
            inflow_gradient=gradient,
        )  # fmt: skip
    L = np.concatenate([loads.force, loads.moment], axis=1)
    T = np.zeros((q.shape[0], 6, 6), dtype=loads.pose.H.dtype)
    T[:, 0:3, 0:3] = np.eye(3)
    T[:, 3:6, 3:6] = loads.pose.H
    R_blade = np.einsum("nji,nj->ni", T, L - L_fb)
    F = (R @ loads.external_force[:, :, None])[:, :, 0]
    M_P = loads.external_moment + cross(loads.pose.tip, loads.external_force)
    M = (R @ M_P[:, :, None])[:, :, 0]
    Q = np.einsum("nij,ni->nj", V, F) + np.einsum("nij,ni->nj", motion.W, M)
    ell = None if nu is None else rotor_loading(loads, rotor.blade.radius, psi_k)
    return R_blade, Q, ell


def _body_rows(model: SimulationModel, z: Array, zd: Array, zdd: Array) -> Array:
    """Return the body's own generalized forces plus the anti-torque's, (n, 4)."""
    motion = body_motion(model.body, z, zd, zdd)
    Q = body_loads(model.body, motion, z, zd)
    torque = np.array([0.0, 0.0, -model.steady_torque])
    return np.asarray(Q + np.einsum("nij,i->nj", motion.W, torque))


def momentum_loading(model: SimulationModel, nu: Array) -> tuple[Array, Array]:
    r"""Return the momentum-theory loading of the inflow states and its derivative.

    Parameters
    ----------
    model
        The simulation model (with inflow states).
    nu
        All three inflow states ``(nu_0, nu_c, nu_s)`` [-], shape (3,).

    Returns
    -------
    g, dg
        :math:`S R\,(2\lambda_0|\lambda_0|,\ |\lambda_0|\nu_c,\ |\lambda_0|\nu_s)` of the
        simulated states [N m], shape (n_nu,), and its Jacobian with respect to them
        (n_nu, n_nu) [N m].

    Notes
    -----
    Hover Pitt-Peters with the total uniform inflow :math:`\lambda_0 = \bar\lambda +
    \nu_0` in the mass-flow parameter (Pitt and Peters, Vertica 5, 1981). Linearized
    about :math:`\nu = 0` it is :math:`S R\,G\,\nu`, with
    :math:`G = \mathrm{diag}(4|\bar\lambda|, |\bar\lambda|, |\bar\lambda|)` of
    :meth:`bearingless.rotor.inflow.InflowModel.gain`; its collective part is the
    equilibrium's momentum relation :math:`C_T = 2\bar\lambda|\bar\lambda|`.
    """
    SR = model.inflow.load_scale
    lam0 = model.equilibrium.inflow_ratio + float(nu[0])
    sign = 1.0 if lam0 >= 0.0 else -1.0
    m = abs(lam0)
    g = SR * np.array([2.0 * lam0 * m, m * nu[1], m * nu[2]])
    dg = SR * np.array([[4.0 * m, 0.0, 0.0], [sign * nu[1], m, 0.0], [sign * nu[2], 0.0, m]])
    a = model.inflow_active
    return g[a], dg[np.ix_(a, a)]


def inflow_rate_factor(model: SimulationModel) -> Array:
    r"""Return :math:`\Omega/(S R\,M)` of the simulated inflow states [1/(N m s)], (n_nu,)."""
    inflow = model.inflow
    a = model.inflow_active
    return np.asarray(inflow.rotor_speed / (inflow.load_scale * inflow.apparent_mass[a]))


# --------------------------------------------------------------------------- complex steps


def _directions(
    model: SimulationModel, kinds: Sequence[str]
) -> tuple[list[list[Direction]], list[Direction], int]:
    """Return the directions of each blade's rows and of the body's rows, and the columns.

    The columns follow ``kinds``, each in state order: a blade kind (``q, qd, qdd``)
    the ``6 n_blades`` blade coordinates, blade-major; a body kind (``z, zd, zdd``) the
    active body coordinates; ``"nu"`` the simulated inflow states. A blade's rows step
    along its own coordinates, the body's and the inflow's; the body's own rows along
    the body coordinates only.
    """
    nb, nz = model.n_blades, len(model.body_dofs)
    nu_active = model.inflow_active
    blades: list[list[Direction]] = [[] for _ in range(nb)]
    body: list[Direction] = []
    col = 0
    for kind in kinds:
        if kind in _BLADE_KINDS:
            for k in range(nb):
                blades[k] += [(kind, i, col + 6 * k + i) for i in range(6)]
            col += 6 * nb
        elif kind == "nu":
            for j, i in enumerate(nu_active):
                for k in range(nb):
                    blades[k].append((kind, int(i), col + j))
            col += nu_active.size
        else:
            for j, i in enumerate(model.body.active):
                direction = (kind, int(i), col + j)
                body.append(direction)
                for k in range(nb):
                    blades[k].append(direction)
            col += nz
    return blades, body, col


def _stepped_rows(base: dict[str, Array], directions: Sequence[Direction]) -> dict[str, Array]:
    """Return complex rows of each kind: ``base``, then ``base + i h e`` per direction."""
    n = 1 + len(directions)
    rows = {kind: np.tile(x.astype(complex), (n, 1)) for kind, x in base.items()}
    for row, (kind, i, _) in enumerate(directions, start=1):
        rows[kind][row, i] += 1j * _H
    return rows


def _blade_batch(
    model: SimulationModel,
    psi: float,
    s: State,
    k: int,
    directions: Sequence[Direction],
    flex: Flexbeams,
    tangent: Array,
    damping: tuple[float, Array],
) -> Batch:
    r"""Return blade ``k``'s complex rows, the flexbeam load of each and their azimuth.

    The flexbeam load follows the rows through its exact tangent ``tangent`` =
    :math:`G = K_{tip} T`: :math:`L_{fb}(q + i h e) = L_{fb}(q) + i h G e`. ``damping``
    is :math:`(\beta_s, W)`: with :math:`\beta_s > 0` each row adds the damping load
    :math:`\beta_s (G \dot q_{row} + W (q_{row} - q))`, :math:`W` its derivative in
    the pose (:func:`bearingless.simulate.flexbeams.damping_tangents`).
    """
    base = {
        "q": s.q[k], "qd": s.qd[k], "qdd": s.qdd[k], "z": s.z, "zd": s.zd, "zdd": s.zdd,
        "nu": np.asarray(s.nu),
    }  # fmt: skip
    rows = _stepped_rows(base, directions)
    dq = rows["q"] - s.q[k]
    loads = flex.loads[k] + dq @ tangent.T
    beta, W = damping
    if beta > 0.0:  # beta = 0 leaves the loads as they were, bit for bit
        loads = loads + beta * (rows["qd"] @ tangent.T + dq @ W.T)
    return rows, loads, np.full(1 + len(directions), psi + model.azimuths[k])


def _identical_blades(model: SimulationModel) -> list[list[int]]:
    """Return the simulated blades grouped by rotor model: one load evaluation per group."""
    groups: dict[int, list[int]] = {}
    for k, rotor in enumerate(model.rotors):
        groups.setdefault(id(rotor), []).append(k)
    return list(groups.values())


def _group_rows(
    model: SimulationModel, rotor: RotorModel, batches: Sequence[Batch], inflow_states: bool
) -> tuple[Array, Array, Array | None]:
    """Return :func:`_blade_rows` of the batches of a group of identical blades, stacked."""
    rows = {kind: np.concatenate([b[0][kind] for b in batches]) for kind in batches[0][0]}
    return _blade_rows(
        model, rotor, np.concatenate([b[2] for b in batches]),
        rows["q"], rows["qd"], rows["qdd"], rows["z"], rows["zd"], rows["zdd"],
        np.concatenate([b[1] for b in batches]), rows["nu"] if inflow_states else None,
    )  # fmt: skip


def _value_and_derivative(rows: Array) -> tuple[Array, Array]:
    """Return the base row's value and the complex-step derivative along the others."""
    return rows[0].real, rows[1:].imag.T / _H


def derivatives(
    model: SimulationModel,
    psi: float,
    s: State,
    flex: Flexbeams,
    kinds: Sequence[str],
) -> tuple[Array, Array]:
    r"""Return the residual ``r`` and its derivatives along ``kinds`` (rows, sum of sizes).

    ``kinds`` pairs a blade kind with a body kind (``("qdd", "zdd")``: the columns are
    the accelerations in state order), ``"nu"`` adds the simulated inflow states.
    Complex-step rows per blade: the base state, then one row per local direction of
    the blade's own coordinates, the body's and the inflow's. The ``N = size`` rows of
    the blades and the body are followed, with inflow states, by the rotor's inflow
    loading :math:`\ell = (R T, -M_Y, M_X)` of the simulated states [N m]
    (:func:`bearingless.rotor.inflow.rotor_loading`; the hub-fixed blade's times ``b``).
    """
    nb, N = model.n_blades, model.size
    active, nu_active = model.body.active, model.inflow_active
    n_nu = nu_active.size
    blade_directions, body_directions, n_columns = _directions(model, kinds)
    r = np.zeros(N + n_nu)
    D = np.zeros((N + n_nu, n_columns))
    body = slice(6 * nb, N)
    ell_scale = model.blades / nb  # the hub-fixed blade: one of b moving collectively
    tangent = [flex.stiffness[k] @ t_matrix(s.q[k]) for k in range(nb)]
    beta = damping_coefficients(model)
    # the pose derivative of the damping load, for the columns of the coordinates only
    needs_W = "q" in kinds and bool(np.any(beta > 0.0))
    W = damping_tangents(model, s.q, s.qd, flex) if needs_W else np.zeros((nb, 6, 6))
    # each blade's T^T (L_b - L_fb), the work of its loads on the body, its inflow loading
    for members in _identical_blades(model):
        batches = [
            _blade_batch(model, psi, s, k, blade_directions[k], flex, tangent[k], (beta[k], W[k]))
            for k in members
        ]
        R_b, Q_b, ell_b = _group_rows(model, model.rotors[members[0]], batches, n_nu > 0)
        start = 0
        for k in members:
            rows_k = slice(start, start + 1 + len(blade_directions[k]))
            start = rows_k.stop
            cols = [c for _, _, c in blade_directions[k]]
            blade = slice(6 * k, 6 * k + 6)
            r[blade], D[blade, cols] = _value_and_derivative(R_b[rows_k])
            value, derivative = _value_and_derivative(Q_b[rows_k, active])
            r[body] += value
            D[body, cols] += derivative
            if ell_b is not None:
                value, derivative = _value_and_derivative(ell_scale * ell_b[rows_k][:, nu_active])
                r[N:] += value
                D[N:, cols] += derivative
    # the body's own inertia, weight, landing gear and the anti-torque
    if len(model.body_dofs):
        rows = _stepped_rows(
            {kind: getattr(s, kind) for kind in ("z", "zd", "zdd")}, body_directions
        )
        value, derivative = _value_and_derivative(
            _body_rows(model, rows["z"], rows["zd"], rows["zdd"])[:, active]
        )
        r[body] += value
        D[body, [c for _, _, c in body_directions]] += derivative
    return r, D


def inflow_residual(model: SimulationModel, loading: Array, nu: Array, nud: Array) -> Array:
    r"""Return the residual of the nonlinear hover Pitt-Peters equations [N m].

    Parameters
    ----------
    model
        The simulation model.
    loading
        The rotor's inflow loading :math:`\ell = (R T, -M_Y, M_X)` of the simulated
        states [N m], shape (n_nu,) (the last rows of :func:`derivatives`).
    nu, nud
        All three inflow states and their time derivatives, shape (3,) [-, 1/s].

    Returns
    -------
    ndarray, shape (n_nu,)
        Zero on a trajectory.

    Notes
    -----
    In the time :math:`\bar t = \Omega t`, with :math:`\lambda_0 = \bar\lambda + \nu_0`
    and :math:`S R = \rho\pi R^2(\Omega R)^2 R` (:mod:`bearingless.rotor.inflow`),

    .. math:: M_0\frac{d\lambda_0}{d\bar t} = C_T - 2\lambda_0|\lambda_0|, \qquad
              M_{c,s}\frac{d\nu_{c,s}}{d\bar t} = C_{c,s} - |\lambda_0|\,\nu_{c,s},

    written as :math:`\ell - S R\,g(\nu) - (S R\,M/\Omega)\,\dot\nu` with
    :math:`\ell = S R\,(C_T, C_c, C_s)` (:func:`momentum_loading`).
    """
    a = model.inflow_active
    g, _ = momentum_loading(model, np.asarray(nu, dtype=float))
    nud_a = np.asarray(nud, dtype=float)[a]
    return np.asarray(loading - g - nud_a / inflow_rate_factor(model))


def _given_or_solved(
    model: SimulationModel, q: Array, given: Sequence[FlexbeamSolution] | None
) -> Flexbeams:
    if given is None:
        return solve_flexbeams(model, q, [model.equilibrium.flexbeam] * model.n_blades)
    return flexbeams_at_pose(model, q, given)


def residual(
    model: SimulationModel,
    psi: float,
    q: Array,
    qd: Array,
    qdd: Array,
    z: Array | None = None,
    zd: Array | None = None,
    zdd: Array | None = None,
    flexbeams: Sequence[FlexbeamSolution] | None = None,
    nu: Array | None = None,
    nud: Array | None = None,
) -> Array:
    """Return the nonlinear residual of the simulated blades, body and inflow at one state.

    Parameters
    ----------
    model
        The simulation model.
    psi
        Azimuth of blade 1 [rad].
    q, qd, qdd
        Coordinates, rates and accelerations of the simulated blades, (n_blades, 6)
        [m, rad; /s; /s^2].
    z, zd, zdd
        All four body coordinates, rates and accelerations (4,); default zero.
    flexbeams
        Flexbeam solutions at ``q`` (solved here when ``None``).
    nu, nud
        All three inflow states ``(nu_0, nu_c, nu_s)`` and their rates (3,) [-, 1/s];
        default zero; ignored for frozen inflow.

    Returns
    -------
    ndarray, shape (size + n_nu,)
        Blade rows ``T^T (L_b - L_fb)`` [N, N m], blade-major, then the active body
        rows [N, N m]: the same residual as
        :func:`bearingless.coupled.stability.equations_of_motion` (zero on a trajectory); with
        dynamic inflow then the rows of :func:`inflow_residual` [N m] of
        :attr:`SimulationModel.inflow_dofs`.
    """
    s = make_state(model, q, qd, z, zd, qdd, zdd, nu)
    flex = _given_or_solved(model, s.q, flexbeams)
    r = derivatives(model, psi, s, flex, ())[0]
    if not model.inflow_dofs:
        return r
    N = model.size
    rates = np.zeros(3) if nud is None else np.asarray(nud, dtype=float)
    # the inflow is driven by the airloads at zero acceleration (the apparent-mass loads
    # of "greenberg" shed no wake; docs/theory.md, section 15), as in the integrand
    still = make_state(model, q, qd, z, zd, None, None, nu)
    loading = derivatives(model, psi, still, flex, ())[0][N:]
    return np.concatenate([r[:N], inflow_residual(model, loading, s.nu, rates)])


def mass_matrix(
    model: SimulationModel,
    psi: float,
    q: Array,
    z: Array | None = None,
) -> Array:
    """Return the mass matrix ``M = -dR/d(accelerations)`` at a configuration.

    Parameters
    ----------
    model
        The simulation model.
    psi
        Azimuth of blade 1 [rad].
    q
        Blade coordinates (n_blades, 6) [m, rad].
    z
        Body coordinates (4,) [m, rad]; default zero.

    Returns
    -------
    ndarray, shape (size, size)
        Symmetric positive definite [kg, kg m, kg m^2], coordinates
        :attr:`SimulationModel.dofs`; exact (the residual is linear in the
        accelerations and the complex step differentiates it to round-off).
    """
    s = make_state(model, q, np.zeros_like(np.asarray(q)), z, None)
    nb = model.n_blades
    flex = Flexbeams((), np.zeros((nb, 6)), np.zeros((nb, 6, 6)))  # M is free of them
    return -derivatives(model, psi, s, flex, ("qdd", "zdd"))[1][: model.size]


def accelerations(
    model: SimulationModel,
    psi: float,
    q: Array,
    qd: Array,
    z: Array | None = None,
    zd: Array | None = None,
    flexbeams: Sequence[FlexbeamSolution] | None = None,
    nu: Array | None = None,
) -> tuple[Array, Array]:
    r"""Return the accelerations that make the residual vanish.

    Parameters
    ----------
    model
        The simulation model.
    psi
        Azimuth of blade 1 [rad].
    q, qd
        Blade coordinates and rates (n_blades, 6) [m, rad; /s].
    z, zd
        Body coordinates and rates (4,); default zero.
    flexbeams
        Flexbeam solutions at ``q`` (solved here when ``None``).
    nu
        Inflow states ``(nu_0, nu_c, nu_s)`` (3,) [-]; default zero.

    Returns
    -------
    qdd, zdd
        Blade accelerations (n_blades, 6) [m/s^2, rad/s^2] and body accelerations (4,),
        zero for suppressed coordinates.

    Notes
    -----
    .. math:: \ddot x = M^{-1} r(q, \dot q, 0), \qquad M = -\partial R/\partial\ddot x.
    """
    s = make_state(model, q, qd, z, zd, nu=nu)
    r, A = derivatives(model, psi, s, _given_or_solved(model, s.q, flexbeams), ("qdd", "zdd"))
    N = model.size
    x = np.linalg.solve(A[:N], -r[:N])
    zdd = np.zeros(4)
    zdd[model.body.active] = x[6 * model.n_blades :]
    return x[: 6 * model.n_blades].reshape(model.n_blades, 6), zdd
