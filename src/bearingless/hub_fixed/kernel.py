r"""Compiled assembly of the hub-fixed blade's equations (numba, float64 and complex128).

What :mod:`~bearingless.hub_fixed.equilibrium` and :mod:`~bearingless.hub_fixed.linearize`
make of a complex-step batch of the blade loads (:class:`bearingless.rotor.StepBatch`),
in compiled loops instead of a few dozen numpy operations on arrays of six to eight
numbers per call (whose cost is numpy's per-call overhead, not arithmetic):

* :func:`equilibrium_rows`: the residual of the equilibrium and its exact Jacobian (the
  generalized forces :math:`T^T (L_b - L_{fb})`, the target row, the momentum balance;
  ``equilibrium`` module docstring), the largest scaled residual, and the Newton step
  and the two branch tangents by one LU factorization of the Jacobian;
* :func:`linear_matrices`: :math:`M, C, K` of [H79] Eq. (6) (``linearize`` module
  docstring) from the derivatives of the loads.

The loops sum in another order than the BLAS products of the numpy forms (and, like
numba's default, without fused multiply-adds), so the results agree with those to
round-off, not bit for bit; the numpy forms are the test oracle
(``tests/hub_fixed/test_hub_fixed_kernel.py``). The kernels read the batch's rows as the
equilibrium lays them out: row ``k`` of the equilibrium's batch perturbs unknown ``k`` of
``x = (q, c, lambda)``. Nothing here calls a kernel of another file (numba's disk cache
is kept per file: a caller would keep a stale copy of a kernel changed elsewhere).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..jit import jit

__all__ = ["equilibrium_rows", "linear_matrices", "load_derivatives"]

Array = NDArray[Any]

# Layout of x = (q, c, lambda) and of the residual rows (equilibrium.UNKNOWNS).
_N_Q = 6
_TARGET_ROW = 6
_INFLOW = 7
_N_X = 8


@jit
def load_derivatives(vectors: Array, first_row: int, step: float, out: Array) -> None:
    r"""Write :math:`\partial(F_b, M_b)/\partial z` of a complex-step batch into ``out``.

    Parameters
    ----------
    vectors
        The batch's vector rows (:data:`bearingless.rotor.kernel.VECTORS`: force, then
        moment), complex128 (11, n, 3).
    first_row
        The batch row of ``out``'s first column.
    step
        The imaginary step of the batch.
    out
        (6, m) float64: column ``j`` the derivative along batch row ``first_row + j``,
        ``Im L / step`` ([N, N m] per unit of the direction).
    """
    for j in range(out.shape[1]):
        for a in range(3):
            out[a, j] = vectors[0, first_row + j, a].imag / step
            out[3 + a, j] = vectors[1, first_row + j, a].imag / step


@jit
def equilibrium_rows(
    vectors: Array,
    matrices: Array,
    inflow_ratio: float,
    tip_force: Array,
    tip_moment: Array,
    K_tip: Array,
    target_is_pitch: bool,
    target_value: float,
    blades: float,
    momentum_factor: float,
    scale: Array,
    step: float,
    R: Array,
    J: Array,
    dL: Array,
    solutions: Array,
    values: Array,
) -> tuple[float, bool]:
    r"""Write the equilibrium's residual, Jacobian, Newton step and tangents at one iterate.

    Parameters
    ----------
    vectors, matrices
        The complex-step batch of the blade loads at ``x`` (:class:`bearingless.rotor.StepBatch`,
        8 rows, row ``k`` perturbing unknown ``k`` of ``x = (q, c, lambda)``).
    inflow_ratio
        ``lambda`` of ``x`` [-] (the momentum row's own dependence on it).
    tip_force, tip_moment
        The flexbeam's tip loads at the pose, ``F_fb`` (3,) [N] and ``M_fb`` (3,) [N m].
    K_tip
        The exact flexbeam tip stiffness there (6, 6).
    target_is_pitch
        Whether the target row is :math:`\theta_{0.75} - \theta_{target}` (else the
        thrust's, :math:`T - T_{target}`).
    target_value
        :math:`\theta_{target}` [rad] or :math:`T_{target}` [N].
    blades
        ``b``: the rotor thrust is ``b`` times the blade's aerodynamic ``F_3`` [-].
    momentum_factor
        :math:`1/(\rho \pi R^2 (\Omega R)^2)`, thrust to :math:`C_T` [1/N] (unused
        unless the residual has the momentum row).
    scale
        The load scale of each residual row, shape (n,).
    step
        The imaginary step of the batch.
    R, J
        Out: the residual (n,) and its Jacobian (n, 8) (column ``INFLOW`` also when
        ``n = 7``: lambda set, not solved for).
    dL
        Out: :math:`\partial(F_b, M_b)/\partial x` (6, 8).
    solutions
        Out (n, 3): :math:`J^{-1}` applied to ``-R`` (the Newton step), to the unit
        vector of the target row and to minus the inflow column of ``J`` (the tangents
        of ``equilibrium._tangents``); undefined when the Jacobian is singular.
    values
        Out (2,): the thrust at ``x`` [N] and :math:`\theta_{0.75}` [rad].

    Returns
    -------
    scaled_residual, singular
        :math:`\max_i |R_i|/s_i` (NaN if a residual is) and whether the LU
        factorization met an exactly zero pivot (LAPACK's criterion of a singular
        matrix).

    Notes
    -----
    With :math:`T = \mathrm{diag}(I, H)` and :math:`u = L_b - L_{fb}` at ``x``:

    .. math:: R_q = T^T u, \qquad
              J_q = T^T \Bigl(\frac{\partial L_b}{\partial x} - K_{tip}\,T\,E_q\Bigr)
                    + \Bigl(\frac{\partial H}{\partial \phi}\Bigr)^T u\,E_\phi,

    (``E`` selecting the columns of ``q`` and of the angles); the target row
    :math:`\theta_{0.75} = \arctan(C_{32}/C_{33})` of the blade frame (or the thrust
    :math:`T = b\,F_{a,3}`), its derivatives by the chain rule on the exact
    complex-step derivatives of :math:`C`; the momentum row
    :math:`\lambda|\lambda| - C_T/2` written as the complex operations of
    :func:`bearingless.rotor.momentum_inflow_residual`.
    """
    n = R.shape[0]
    H0 = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            H0[i, j] = matrices[3, 0, i, j].real
    # unbalance u = L_b - L_fb at x, and dL/dx (batch row k: unknown k)
    u = np.empty(6)
    for a in range(3):
        u[a] = vectors[0, 0, a].real - tip_force[a]
        u[3 + a] = vectors[1, 0, a].real - tip_moment[a]
    load_derivatives(vectors, 0, step, dL)
    # D = dL/dx - K_tip T in the columns of q
    D = dL.copy()
    for a in range(6):
        for b in range(3):
            D[a, b] -= K_tip[a, b]
            D[a, 3 + b] -= K_tip[a, 3] * H0[0, b] + K_tip[a, 4] * H0[1, b] + K_tip[a, 5] * H0[2, b]
    # [H79] generalized forces: rows of the translations as they are, of the angles H^T
    for a in range(3):
        R[a] = u[a]
        R[3 + a] = H0[0, a] * u[3] + H0[1, a] * u[4] + H0[2, a] * u[5]
        for k in range(_N_X):
            J[a, k] = D[a, k]
            J[3 + a, k] = H0[0, a] * D[3, k] + H0[1, a] * D[4, k] + H0[2, a] * D[5, k]
    # d(H^T)/d(angle k) acting on the moment unbalance (batch rows 3..5 perturb the angles)
    for a in range(3):
        for k in range(3):
            s = (
                u[3] * matrices[3, 3 + k, 0, a].imag
                + u[4] * matrices[3, 3 + k, 1, a].imag
                + u[5] * matrices[3, 3 + k, 2, a].imag
            )
            J[3 + a, 3 + k] += s / step
    # the target: theta_0.75 = arctan(C_32 / C_33) of C_hub_blade, or the thrust b F_a3
    y0, z0 = matrices[2, 0, 2, 1].real, matrices[2, 0, 2, 2].real
    pitch = math.atan(y0 / z0)
    thrust = blades * vectors[2, 0, 2].real
    values[0], values[1] = thrust, pitch
    if target_is_pitch:
        R[_TARGET_ROW] = pitch - target_value
        rr = y0 * y0 + z0 * z0
        for k in range(_N_X):
            dy, dz = matrices[2, k, 2, 1].imag, matrices[2, k, 2, 2].imag
            J[_TARGET_ROW, k] = (z0 * dy - y0 * dz) / rr / step
    else:
        R[_TARGET_ROW] = thrust - target_value
        for k in range(_N_X):
            J[_TARGET_ROW, k] = (blades * vectors[2, k, 2].imag) / step
    if n > _INFLOW:
        # lambda |lambda| - C_T / 2, complex row by row (momentum_inflow_residual)
        sign = 1.0 if inflow_ratio >= 0.0 else -1.0
        lam = inflow_ratio
        for k in range(_N_X):
            lam_im = step if k == _INFLOW else 0.0
            ct_re = blades * vectors[2, k, 2].real * momentum_factor
            ct_im = blades * vectors[2, k, 2].imag * momentum_factor
            re = (lam * lam - lam_im * lam_im) * sign - 0.5 * ct_re
            im = (lam * lam_im + lam_im * lam) * sign - 0.5 * ct_im
            if k == 0:
                R[_INFLOW] = re
            J[_INFLOW, k] = im / step
    worst = 0.0
    for i in range(n):
        v = abs(R[i] / scale[i])
        if v != v:  # NaN: the largest, as numpy's max
            worst = v
            break
        worst = max(worst, v)
    for i in range(n):
        solutions[i, 0] = -R[i]
        solutions[i, 1] = 1.0 if i == _TARGET_ROW else 0.0
        solutions[i, 2] = -J[i, _INFLOW]
    A = J[:, :n].copy()
    singular = _lu_solve(A, solutions)
    return worst, singular


@jit
def _lu_solve(A: Array, B: Array) -> bool:
    """Overwrite ``B`` with ``A^{-1} B`` by Gaussian elimination with partial pivoting.

    ``A`` (n, n) is overwritten by its factors. Returns whether a pivot was exactly zero
    (``B`` then undefined), LAPACK ``getrf``'s test of a singular matrix.
    """
    n = A.shape[0]
    m = B.shape[1]
    for k in range(n):
        p = k
        big = abs(A[k, k])
        for i in range(k + 1, n):
            if abs(A[i, k]) > big:
                big, p = abs(A[i, k]), i
        if A[p, k] == 0.0:
            return True
        if p != k:
            for j in range(n):
                A[k, j], A[p, j] = A[p, j], A[k, j]
            for j in range(m):
                B[k, j], B[p, j] = B[p, j], B[k, j]
        for i in range(k + 1, n):
            f = A[i, k] / A[k, k]
            A[i, k] = f
            for j in range(k + 1, n):
                A[i, j] -= f * A[k, j]
            for j in range(m):
                B[i, j] -= f * B[k, j]
    for k in range(n - 1, -1, -1):
        for j in range(m):
            s = B[k, j]
            for i in range(k + 1, n):
                s -= A[k, i] * B[i, j]
            B[k, j] = s / A[k, k]
    return False


@jit
def linear_matrices(
    vectors: Array,
    matrices: Array,
    rate_row: int,
    dL_dq: Array,
    K_tip: Array,
    step: float,
    M: Array,
    C: Array,
    K: Array,
) -> None:
    r"""Write [H79] Eq. (6)'s ``M, C, K`` of the hub-fixed blade.

    Parameters
    ----------
    vectors, matrices
        The complex-step batch of the blade loads at the equilibrium
        (:class:`bearingless.rotor.StepBatch`): rows ``rate_row ... rate_row + 5`` perturb
        the rates, the next six the accelerations.
    rate_row
        The batch row of the first rate.
    dL_dq
        :math:`\partial(F_b, M_b)/\partial q` (6, 6) at the equilibrium.
    K_tip
        The exact flexbeam tip stiffness (6, 6).
    step
        The imaginary step of the batch.
    M, C, K
        Out (6, 6).

    Notes
    -----
    .. math:: M = -T^T \frac{\partial L_b}{\partial \ddot q}, \quad
              C = -T^T \frac{\partial L_b}{\partial \dot q}, \quad
              K = T^T \Bigl(K_{tip} T - \frac{\partial L_b}{\partial q}\Bigr),

    :math:`T = \mathrm{diag}(I, H)`, ``H`` of the rate row (at the equilibrium's ``q``).
    """
    H = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            H[i, j] = matrices[3, rate_row, i, j].real
    dL = np.empty((6, 12))
    load_derivatives(vectors, rate_row, step, dL)
    B = np.empty((6, 6))  # K_tip T - dL/dq
    for a in range(6):
        for b in range(3):
            B[a, b] = K_tip[a, b] - dL_dq[a, b]
            B[a, 3 + b] = (
                K_tip[a, 3] * H[0, b] + K_tip[a, 4] * H[1, b] + K_tip[a, 5] * H[2, b]
            ) - dL_dq[a, 3 + b]
    for a in range(3):
        for b in range(6):
            C[a, b] = -dL[a, b]
            M[a, b] = -dL[a, 6 + b]
            K[a, b] = B[a, b]
            C[3 + a, b] = -(H[0, a] * dL[3, b] + H[1, a] * dL[4, b] + H[2, a] * dL[5, b])
            M[3 + a, b] = -(
                H[0, a] * dL[3, 6 + b] + H[1, a] * dL[4, 6 + b] + H[2, a] * dL[5, 6 + b]
            )
            K[3 + a, b] = H[0, a] * B[3, b] + H[1, a] * B[4, b] + H[2, a] * B[5, b]
