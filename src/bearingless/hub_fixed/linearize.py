r"""Exact linearization about the equilibrium: ``M q'' + C q' + K q = 0``.

[H79] "Linearized Perturbation Equations", Eq. (6), for the hub-fixed blade (6 degrees
of freedom in the rotating frame). With :math:`L_b(q, \dot q, \ddot q)` the blade-side
loads (force and moment about ``P``, hub components; :func:`bearingless.rotor.blade_loads`),
:math:`L_{fb}(q)` the flexbeam's, and :math:`T = \mathrm{diag}(I, H)` the map from
coordinate rates to ``(dr_P, dphi)``, the generalized equations
:math:`T^T (L_b - L_{fb}) = 0` linearize to

.. math:: M = -T^T \frac{\partial L_b}{\partial \ddot q}, \qquad
          C = -T^T \frac{\partial L_b}{\partial \dot q}, \qquad
          K = T^T \Bigl(K_{tip} T - \frac{\partial L_b}{\partial q}\Bigr),

the derivative of :math:`T^T` dropping out because the bracket vanishes at equilibrium.
With structural damping (``flexbeam.damping_coefficient`` :math:`\beta_s > 0`) the
flexbeam's tip loads gain :math:`\beta_s \dot L_{fb} = \beta_s K_{tip} T \dot q` and
:math:`C` gains :func:`flexbeam_damping` (``docs/theory.md`` §4.9).
:math:`K_{tip}` is the exact flexbeam tip stiffness; the blade-load derivatives are
complex-step derivatives (step :math:`10^{-30}`: exact to round-off, no subtractive
cancellation) in one batched evaluation (:class:`bearingless.rotor.StepBatch`): the 12
directions of :math:`\dot q` and :math:`\ddot q`, and :math:`\partial L_b/\partial q`
those the equilibrium's last Newton iterate took at the same state
(:attr:`Equilibrium.load_derivatives`, the same numbers); for an equilibrium without
them, or of another model, the 6 directions of ``q`` join the batch. The matrices are
assembled in compiled loops (:func:`bearingless.hub_fixed.kernel.linear_matrices`). The
control input and the inflow are frozen at their equilibrium values ([H79]'s
quasi-steady model).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..rotor import BLADE_DOFS, ROTATION, STEP_DIRECTIONS, StepBatch, step_directions
from .equilibrium import Equilibrium, RotorModel
from .kernel import linear_matrices, load_derivatives

__all__ = ["LinearSystem", "flexbeam_damping", "linearize_hub_fixed"]

Array = NDArray[Any]
_COMPLEX_STEP = 1e-30
_N = len(BLADE_DOFS)
#: The batch's rows: the rates and accelerations of q (in the order of
#: :data:`~bearingless.rotor.STEP_DIRECTIONS`) ...
_RATES = step_directions(STEP_DIRECTIONS[_N : 3 * _N])
#: ... after the coordinates q themselves when the equilibrium does not carry their rows.
_ALL = step_directions(STEP_DIRECTIONS[: 3 * _N])


@dataclass(frozen=True, slots=True)
class LinearSystem:
    """Linear system ``M x'' + C x' + K x = 0`` with named coordinates.

    Coordinates named in ``first_order`` have zero rows and columns in ``M``
    (:func:`bearingless.linear.eigen.mixed_order_form`).
    """

    M: Array  #: mass matrix [kg, kg m, kg m^2]
    C: Array  #: damping and gyroscopic matrix
    K: Array  #: stiffness matrix
    dofs: tuple[str, ...]  #: coordinate names, in order
    frame: str  #: "rotating" or "fixed"
    rotor_speed: float  #: Omega [rad/s]
    #: first-order coordinates (inflow states): no inertia, rows of rate and state terms
    first_order: tuple[str, ...] = ()


def linearize_hub_fixed(rotor: RotorModel, eq: Equilibrium) -> LinearSystem:
    """Return the exact linearized equations of one blade about a fixed hub.

    Parameters
    ----------
    rotor
        The rotor model.
    eq
        The equilibrium to linearize about.

    Returns
    -------
    LinearSystem
        6x6 ``M, C, K`` in the rotating frame, coordinates ``(u, v, w, zeta, beta, theta)``.
    """
    state = eq.state
    dL_dq = _carried_derivatives(rotor, eq, state)
    if dL_dq is None:
        batch = StepBatch.allocate(rotor.kernel, _ALL, _COMPLEX_STEP)
        batch.evaluate(state)
        dL_dq = np.empty((_N, _N))
        load_derivatives(batch.vectors, 0, _COMPLEX_STEP, dL_dq)
        rate_row = _N
    else:
        batch = StepBatch.allocate(rotor.kernel, _RATES, _COMPLEX_STEP)
        batch.evaluate(state)
        rate_row = 0
    M, C, K = np.empty((_N, _N)), np.empty((_N, _N)), np.empty((_N, _N))
    K_tip = np.ascontiguousarray(eq.tip_stiffness, dtype=float)
    linear_matrices(batch.vectors, batch.matrices, rate_row, dL_dq, K_tip, _COMPLEX_STEP, M, C, K)
    beta = rotor.cfg.flexbeam.damping_coefficient
    if beta > 0.0:  # beta = 0 leaves C as it was, bit for bit
        T = np.eye(_N)
        T[ROTATION, ROTATION] = batch.matrices[3, rate_row].real  # H at eq.q
        C = C + flexbeam_damping(beta, eq.tip_stiffness, T)
    return LinearSystem(
        M=M, C=C, K=K, dofs=BLADE_DOFS, frame="rotating", rotor_speed=rotor.blade.rotor_speed
    )


def _carried_derivatives(rotor: RotorModel, eq: Equilibrium, state: Array) -> Array | None:
    """Return the equilibrium's ``dL_b/dx`` (6, 8) if they are this model's at ``state``.

    They are when the equilibrium was solved for the model (its ``key``) and its
    :attr:`~Equilibrium.load_derivatives` were taken at ``state``, the equilibrium's own
    ``(q, c, lambda)`` (a replaced ``q`` would leave them behind); else None.
    """
    carried = eq.load_derivatives
    if carried is None or eq.key != rotor.key or carried.wrt_state.shape != (_N, state.size):
        return None
    if carried.state.tolist() != state.tolist():
        return None
    return np.ascontiguousarray(carried.wrt_state, dtype=float)


def flexbeam_damping(beta: float, tip_stiffness: Array, T: Array) -> Array:
    r"""Return the flexbeam's structural damping matrix ``beta_s T^T K_tip T``.

    Parameters
    ----------
    beta
        :math:`\beta_s`, ``flexbeam.damping_coefficient`` [s].
    tip_stiffness
        :math:`K_{tip} = \partial(F, M)/\partial(u, \phi)`, the exact tip stiffness at the
        pose (6, 6) [N/m, N, N, N m].
    T
        :math:`T = \mathrm{diag}(I, H)`, coordinate rates to ``(dr_P, dphi)`` at the pose
        (6, 6) [-].

    Returns
    -------
    ndarray, shape (6, 6)
        :math:`C_{fb}` in the coordinates ``(u, v, w, zeta, beta, theta)``
        [N s/m, N s, N s, N m s].

    Notes
    -----
    The flexbeam's tip loads are :math:`L_{fb}(q) + \beta_s \dot L_{fb}` with
    :math:`\dot L_{fb} = K_{tip} T \dot q` (``docs/theory.md`` §4.9), whose generalized
    force :math:`T^T \beta_s K_{tip} T \dot q` is

    .. math:: C_{fb} = \beta_s\,T^T K_{tip} T,

    :math:`\beta_s` times the flexbeam's share :math:`T^T K_{tip} T` of the stiffness
    :math:`K`. Its symmetric part is positive definite where that of :math:`K_{tip}` is;
    its antisymmetric part, :math:`-\tfrac12\beta_s H^T [M]_\times H` in the rotations
    (§4.6, ``M`` the tip moment), does no work.
    """
    out: Array = beta * (T.T @ (tip_stiffness @ T))
    return out
