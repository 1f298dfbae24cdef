r"""The exact rotating-frame linear system of the rotor on a moving hub.

The equations of motion are those of :mod:`bearingless.coupled.stability` ([H79]
"Linearized Perturbation Equations"; ``docs/theory.md`` §12). About the hover
equilibrium (all blades at the hub-fixed equilibrium, body at rest) the rotating-frame
``M, C, K`` of the b blades, the body and the inflow states follow by complex-step
differentiation of the exact blade loads under the hub motion (30 directions per
blade, 33 with inflow states, in one batched evaluation per group of identical
blades), the exact flexbeam tangent stiffness and the flexbeam's structural damping
(:func:`bearingless.hub_fixed.flexbeam_damping`, on the blade rows only: the flexbeam is
internal to blade and hub), the body's own loads and the anti-torque moment (§12,
"Linearization"). The azimuth enters only through
:math:`R_3(\psi_k)`, so each entry is a trigonometric polynomial of degree at most 2
in :math:`\psi`: eight samples rebuild it exactly for the Floquet analysis
(:func:`periodic_rotating_frame_system`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..frames import angular_velocity_matrix, cross
from ..hub_fixed import Equilibrium, RotorModel, blade_loads, flexbeam_damping
from ..rotor import ROTATION, inflow_field, rotor_loading
from .fuselage import body_loads, body_motion
from .model import RotorBodyModel

__all__ = ["periodic_rotating_frame_system", "rotating_frame_system", "rotating_frame_systems"]

Array = NDArray[Any]
_H = 1e-30  # complex step
_N_AZIMUTH = 8  # samples reconstructing harmonics 0..2 of the azimuth dependence exactly


def _load_steps(n: int) -> tuple[Array, Array, Array, Array, Array, Array]:
    """Return the complex steps of the rows of one batched load evaluation.

    Rows 0-5 step the blade coordinates ``q``, 6-11 their rates, 12-17 their
    accelerations, 18-21 the body coordinates ``z``, 22-25 their rates, 26-29 their
    accelerations (of size ``i 1e-30``); rows from 30 on (the inflow states') none.
    Returns ``dq, dqd, dqdd`` (n, 6) and ``z, zd, zdd`` (n, 4), complex.
    """
    steps = 1j * _H * np.eye(n, 30)
    return (
        steps[:, 0:6],
        steps[:, 6:12],
        steps[:, 12:18],
        steps[:, 18:22],
        steps[:, 22:26],
        steps[:, 26:30],
    )


def _body_steps() -> tuple[Array, Array, Array]:
    """Return the complex steps ``z, zd, zdd`` (12, 4) of the body: four rows each."""
    steps = 1j * _H * np.eye(12)
    return steps[:, 0:4], steps[:, 4:8], steps[:, 8:12]


def _body_work(loads: Any, R: Array, V: Array, W: Array, nk: int, n: int) -> tuple[Array, Array]:
    """Return the derivatives of the external blade loads' work on a body motion.

    Parameters
    ----------
    loads
        The batched blade loads (:func:`bearingless.rotor.blade_loads`), ``nk n`` rows.
    R, V, W
        The blade hub frame in body axes and the maps of the body rates to the hub's
        velocity and angular velocity (:meth:`RotorBodyModel.hub_motion`).
    nk, n
        Azimuths and complex steps per azimuth.

    Returns
    -------
    dQ, M_hub
        ``dQ`` (nk, 4, n): the body generalized force's derivative in each step, the
        work of the external loads on a body motion with the blade held; ``M_hub``
        (nk n, 3): their moment about the hub center, hub components.
    """
    F = (R @ loads.external_force[:, :, None])[:, :, 0]
    M_hub = loads.external_moment + cross(loads.pose.tip, loads.external_force)
    M = (R @ M_hub[:, :, None])[:, :, 0]
    Q = np.einsum("nij,ni->nj", V, F) + np.einsum("nij,ni->nj", W, M)
    dQ = np.swapaxes((Q.imag / _H).reshape(nk, n, 4), 1, 2)
    return dQ, M_hub


def _body_rows_of_blade(M: Array, C: Array, K: Array, rows: slice, body: slice, dQ: Array) -> None:
    """Add one blade's work on the body motion (``dQ`` (4, 30)) to the body rows.

    Columns of the blade's coordinates, rates and accelerations, then the body's own
    (:func:`_body_work`).
    """
    K[body, rows] = -dQ[:, 0:6]
    C[body, rows] = -dQ[:, 6:12]
    M[body, rows] = -dQ[:, 12:18]
    K[body, body] -= dQ[:, 18:22]
    C[body, body] -= dQ[:, 22:26]
    M[body, body] -= dQ[:, 26:30]


def _blade_rows(
    model: RotorBodyModel, rotor: RotorModel, azimuths: Array, eq: Equilibrium
) -> tuple[Array, Array, Array, Array]:
    """Complex-step derivatives of the loads of blades of one model and their body work.

    ``azimuths`` (nk,) are the blades' azimuths psi_k (any blades, any rotor azimuths).
    Returns ``dL`` (nk, 6, n) of the blade-side loads, ``dQ`` (nk, 4, n) of the body
    generalized force, ``dl`` (nk, 3, n) of the blades' inflow loading
    (:func:`bearingless.rotor.inflow.rotor_loading`) and the blades' ``T`` matrix. Columns:
    q, qd, qdd of the blade (6 each), z, zd, zdd of the body (4 each), then with inflow
    states nu_0, nu_c, nu_s (n = 33; else n = 30). All go through one batched
    evaluation of the loads.
    """
    nk, n = len(azimuths), 33 if model.inflow.has_states else 30
    dq, qd, qdd, z, zd, zdd = _load_steps(n)
    q = eq.q + dq

    def tile(x: Array) -> Array:
        return np.tile(x, (nk, 1))

    psi_k = np.repeat(np.asarray(azimuths, dtype=float), n)
    motion, hub, R, V = model.hub_motion(psi_k, tile(z), tile(zd), tile(zdd))
    lam: Array | float = eq.inflow_ratio
    gradient: Array | None = None
    if n > 30:
        nu = np.zeros((n, 3), complex)
        nu[30:] += 1j * _H * np.eye(3)
        d_lam, gradient = inflow_field(psi_k, tile(nu))
        lam = eq.inflow_ratio + d_lam
    loads = blade_loads(rotor, tile(q), tile(qd), tile(qdd), eq.control_input, lam, hub, gradient)
    L = np.concatenate([loads.force, loads.moment], axis=1).imag / _H  # (nk n, 6)
    dL = np.swapaxes(L.reshape(nk, n, 6), 1, 2)
    dQ, _ = _body_work(loads, R, V, motion.W, nk, n)
    ell = rotor_loading(loads, rotor.blade.radius, psi_k)
    dl = np.swapaxes((ell.imag / _H).reshape(nk, n, 3), 1, 2)
    T = np.eye(6)
    T[3:, 3:] = angular_velocity_matrix(*eq.q[ROTATION])
    return dL, dQ, dl, T


def _anti_torque_derivative(model: RotorBodyModel, eq: Equilibrium) -> Array:
    """Return the derivative (4, 12) of the anti-torque's work on the body motion."""
    torque = model.steady_torque(eq)
    E4 = 1j * _H * np.eye(4)
    Z = np.zeros((12, 4), complex)
    z = Z.copy()
    z[0:4] += E4
    motion = body_motion(model.body, z, Z, Z)
    M = np.broadcast_to(np.array([0.0, 0.0, -torque]), (12, 3))
    Q = np.einsum("nij,ni->nj", motion.W, M)
    out: Array = Q.imag.T / _H
    return out


def _body_derivative(model: RotorBodyModel) -> Array:
    """Return the derivative (4, 12) of the body's own generalized forces."""
    z, zd, zdd = _body_steps()
    motion = body_motion(model.body, z, zd, zdd)
    out: Array = body_loads(model.body, motion, z, zd).imag.T / _H
    return out


def _body_rows(model: RotorBodyModel, eq: Equilibrium) -> Array:
    """Return the body's own and the anti-torque's derivatives (4, 12): psi-independent."""
    return _body_derivative(model) + _anti_torque_derivative(model, eq)


def rotating_frame_system(
    model: RotorBodyModel, eq: Equilibrium, psi: float, body_rows: Array | None = None
) -> tuple[Array, Array, Array]:
    """Return the exact rotating-frame ``M, C, K`` of the rotor-body system at azimuth ``psi``.

    Parameters
    ----------
    model
        The rotor-body model.
    eq
        The hover equilibrium of the blades (body at rest).
    psi
        Azimuth of blade 1 [rad].
    body_rows
        The azimuth-independent body terms, when already computed for this
        equilibrium (internal; ``None`` computes them).

    Returns
    -------
    M, C, K
        Square matrices of size ``6 b + n_body (+ 3 inflow states)``, coordinates
        :attr:`RotorBodyModel.dofs`; the inflow rows are first order
        (:mod:`bearingless.rotor.inflow`).
    """
    return rotating_frame_systems(model, eq, [psi], body_rows)[0]


def rotating_frame_systems(
    model: RotorBodyModel,
    eq: Equilibrium,
    psis: Sequence[float],
    body_rows: Array | None = None,
) -> list[tuple[Array, Array, Array]]:
    """Return the exact rotating-frame ``M, C, K`` of the rotor-body system at azimuth ``psi``.

    Parameters
    ----------
    model
        The rotor-body model.
    eq
        The hover equilibrium of the blades (body at rest).
    psis
        Azimuths of blade 1 [rad].
    body_rows
        As :func:`rotating_frame_system`.

    Returns
    -------
    list of (M, C, K)
        :func:`rotating_frame_system` at each azimuth, from one batched evaluation of
        the blade loads per group of identical blades.
    """
    dB = _body_rows(model, eq) if body_rows is None else body_rows
    b, nq = model.b, 6
    n_nu = len(model.inflow_dofs)
    n_all = nq * b + 4 + n_nu
    out = [tuple(np.zeros((n_all, n_all)) for _ in range(3)) for _ in psis]
    body = slice(nq * b, nq * b + 4)
    nu = slice(nq * b + 4, n_all)
    groups: dict[int, list[int]] = {}
    for k, blade in enumerate(model.blades):
        groups.setdefault(id(blade), []).append(k)
    for blades in groups.values():
        entries = [(i, k) for i in range(len(psis)) for k in blades]
        azimuths = np.array([psis[i] + 2.0 * np.pi * k / b for i, k in entries])
        rotor = model.blades[blades[0]]
        dLs, dQs, dls, T = _blade_rows(model, rotor, azimuths, eq)
        beta = rotor.cfg.flexbeam.damping_coefficient
        C_fb = flexbeam_damping(beta, eq.tip_stiffness, T) if beta > 0.0 else None
        for (i, k), dL, dQ, dl in zip(entries, dLs, dQs, dls, strict=True):
            M, C, K = out[i]
            rows = slice(nq * k, nq * (k + 1))
            K[rows, rows] = T.T @ (eq.tip_stiffness @ T - dL[:, 0:6])
            C[rows, rows] = -T.T @ dL[:, 6:12]
            if C_fb is not None:
                C[rows, rows] += C_fb
            M[rows, rows] = -T.T @ dL[:, 12:18]
            K[rows, body] = -T.T @ dL[:, 18:22]
            C[rows, body] = -T.T @ dL[:, 22:26]
            M[rows, body] = -T.T @ dL[:, 26:30]
            _body_rows_of_blade(M, C, K, rows, body, dQ)
            if n_nu:
                # The inflow is driven by the airloads at zero acceleration (the
                # apparent-mass loads of "greenberg" shed no wake): no inertia in the
                # inflow rows (bearingless.rotor.inflow; docs/theory.md, section 15).
                K[rows, nu] = -T.T @ dL[:, 30:33]
                K[body, nu] -= dQ[:, 30:33]
                K[nu, rows] = -dl[:, 0:6]
                C[nu, rows] = -dl[:, 6:12]
                K[nu, body] -= dl[:, 18:22]
                C[nu, body] -= dl[:, 22:26]
                K[nu, nu] -= dl[:, 30:33]
    keep = np.r_[np.arange(nq * b), nq * b + model.body.active, nq * b + 4 + np.arange(n_nu)]
    ix = np.ix_(keep, keep)
    result = []
    for M, C, K in out:
        K[body, body] -= dB[:, 0:4]
        C[body, body] -= dB[:, 4:8]
        M[body, body] -= dB[:, 8:12]
        if n_nu:
            inflow = model.inflow
            K[nu, nu] += np.diag(inflow.load_scale * inflow.gain(eq.inflow_ratio))
            C[nu, nu] += np.diag(inflow.load_scale * inflow.apparent_mass / inflow.rotor_speed)
        result.append((M[ix], C[ix], K[ix]))
    return result


def periodic_rotating_frame_system(
    model: RotorBodyModel, eq: Equilibrium
) -> Callable[[float], tuple[Array, Array, Array]]:
    """Return ``psi -> (M, C, K)``, the rotating-frame system at any azimuth.

    Parameters
    ----------
    model
        The rotor-body model (blades may differ).
    eq
        The hover equilibrium of the blades (body at rest).

    Returns
    -------
    callable
        ``psi [rad] -> (M, C, K)`` of :func:`rotating_frame_system`, rebuilt from its
        harmonics 0..2 in ``psi``, which eight azimuth samples give exactly (module
        docstring).
    """
    psis = 2.0 * np.pi * np.arange(_N_AZIMUTH) / _N_AZIMUTH
    samples = np.array([np.stack(x) for x in rotating_frame_systems(model, eq, list(psis))])
    coef = np.fft.rfft(samples, axis=0) / _N_AZIMUTH
    harmonics = np.arange(coef.shape[0])

    def system(psi: float) -> tuple[Array, Array, Array]:
        w = np.where((harmonics == 0) | (harmonics == _N_AZIMUTH // 2), 1.0, 2.0)
        phase = w * np.exp(1j * harmonics * psi)
        out = np.einsum("h,hmij->mij", phase, coef).real
        return out[0], out[1], out[2]

    return system
