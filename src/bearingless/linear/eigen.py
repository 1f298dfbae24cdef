r"""Eigen-analysis of linear systems: eigenvalues, damping, participation and labels.

The linearized perturbation equations of [H79] (Eq. (6)) are

.. math:: M \ddot q + C \dot q + K q = 0,

solved "as a conventional eigenvalue problem" in first-order form (``docs/theory.md``
§10). This module writes the first-order form (:func:`state_matrix`,
:func:`first_order_form`, and :func:`mixed_order_form` for coordinates without inertia
such as the inflow states) and solves it (:func:`second_order_modes`,
:func:`first_order_modes`, :func:`mixed_order_modes`).

The eigen-solution becomes :class:`Modes`: one entry per complex-conjugate pair of
eigenvalues and one per real eigenvalue, with decay rate, frequency, damping ratio,
participation and label; ``s = -sigma + i omega`` [1/s], stable for ``sigma > 0``.
The records and :func:`modes_from_eigenvectors`, which builds them (also for the
Floquet analysis, :mod:`bearingless.linear.floquet`), are in :mod:`bearingless.linear.modes`
and re-exported here.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from ..errors import BearinglessError
from .modes import Mode, Modes, modes_from_eigenvectors

__all__ = [
    "Mode",
    "Modes",
    "finite_eigenpairs",
    "first_order_form",
    "first_order_modes",
    "mixed_order_form",
    "mixed_order_modes",
    "modes_from_eigenvectors",
    "second_order_modes",
    "state_matrix",
]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

#: Smallest reciprocal condition number accepted for a mass matrix (or ``E``) [-].
#: Below it the inverse carries no correct digits of the largest eigenvalues.
RCOND_MIN = 1e-12


def _square(name: str, a: ArrayLike, n: int | None = None) -> FloatArray:
    if type(a) is np.ndarray and a.dtype == np.float64:  # the package's own matrices
        arr: FloatArray = a
    else:
        arr = np.asarray(a)
        if np.iscomplexobj(arr):
            raise BearinglessError(f"{name}: must be real, got dtype {arr.dtype}")
        arr = np.asarray(arr, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[0] != arr.shape[1]:
        raise BearinglessError(f"{name}: must be a square matrix, got shape {arr.shape}")
    if n is not None and arr.shape[0] != n:
        raise BearinglessError(f"{name}: must be {n} x {n}, got shape {arr.shape}")
    if not np.isfinite(arr).all():
        raise BearinglessError(f"{name}: has non-finite entries")
    return arr


def _require_nonsingular(name: str, a: FloatArray) -> None:
    if a.size == 0:
        return
    sv = np.linalg.svd(a, compute_uv=False)
    rcond = sv[-1] / sv[0] if sv[0] > 0.0 else 0.0
    if rcond < RCOND_MIN:
        raise BearinglessError(
            f"{name} is singular: reciprocal condition number {rcond:.3g} < {RCOND_MIN:g}; "
            "every degree of freedom needs inertia (a massless coordinate must be "
            "condensed out or written as a first-order state)"
        )


def first_order_form(M: ArrayLike, C: ArrayLike, K: ArrayLike) -> tuple[FloatArray, FloatArray]:
    r"""Return ``(A, E)`` of the first-order form ``E x' = A x`` with ``x = [q, q']``.

    Parameters
    ----------
    M, C, K
        Mass [kg, kg m^2], damping [N s/m, N m s/rad] and stiffness [N/m, N m/rad]
        matrices, ``n x n``.

    Returns
    -------
    A, E
        ``2n x 2n`` matrices [1 and 1/s scaled as M, C, K].

    Notes
    -----
    .. math::

        \begin{bmatrix} I & 0 \\ 0 & M \end{bmatrix} \dot x =
        \begin{bmatrix} 0 & I \\ -K & -C \end{bmatrix} x

    Extra first-order states (inflow, elastomer internal variables) are appended by
    bordering ``A`` and ``E``; :func:`first_order_modes` then takes the positions of
    the displacements in the state vector. Unlike :func:`state_matrix`, no inverse of
    ``M`` is formed.
    """
    M_ = _square("M", M)
    n = M_.shape[0]
    C_ = _square("C", C, n)
    K_ = _square("K", K, n)
    eye = np.eye(n)
    zero = np.zeros((n, n))
    A = np.block([[zero, eye], [-K_, -C_]])
    E = np.block([[eye, zero], [zero, M_]])
    return A, E


def state_matrix(M: ArrayLike, C: ArrayLike, K: ArrayLike) -> FloatArray:
    r"""Return the state matrix ``A`` of ``x' = A x`` with ``x = [q, q']`` [1/s scaled].

    Parameters
    ----------
    M, C, K
        Mass, damping and stiffness matrices, ``n x n``; ``M`` nonsingular.

    Returns
    -------
    numpy.ndarray
        ``2n x 2n``.

    Raises
    ------
    BearinglessError
        If ``M`` is singular (reciprocal condition number below ``RCOND_MIN``).

    Notes
    -----
    .. math:: A = \begin{bmatrix} 0 & I \\ -M^{-1} K & -M^{-1} C \end{bmatrix}

    Examples
    --------
    >>> state_matrix([[2.0]], [[0.0]], [[8.0]]).tolist()
    [[0.0, 1.0], [-4.0, -0.0]]
    """
    M_ = _square("M", M)
    n = M_.shape[0]
    return _state_matrix(M_, _square("C", C, n), _square("K", K, n))


def _state_matrix(M_: FloatArray, C_: FloatArray, K_: FloatArray) -> FloatArray:
    """Return :func:`state_matrix` of matrices already checked by :func:`_square`."""
    n = M_.shape[0]
    _require_nonsingular("M", M_)
    # one solve for both right-hand sides (scipy's lu_solve costs ~0.3 ms of wrapping)
    MinvKC = np.linalg.solve(M_, np.concatenate((K_, C_), axis=1))
    A = np.empty((2 * n, 2 * n))
    A[:n] = _upper_rows(n)
    np.negative(MinvKC, out=A[n:])
    return A


@functools.lru_cache(maxsize=8)
def _upper_rows(n: int) -> FloatArray:
    """Return ``[0 I]``, the first ``n`` rows of every ``2n x 2n`` state matrix (read-only)."""
    rows = np.zeros((n, 2 * n))
    np.fill_diagonal(rows[:, n:], 1.0)
    rows.setflags(write=False)
    return rows


def second_order_modes(
    M: ArrayLike,
    C: ArrayLike,
    K: ArrayLike,
    dof_names: Sequence[str],
    *,
    labels: Mapping[str, str] | None = None,
    rotor_speed: float | None = None,
    weights: ArrayLike | None = None,
) -> Modes:
    r"""Return the modes of ``M q'' + C q' + K q = 0``.

    Parameters
    ----------
    M, C, K
        Mass, damping and stiffness matrices, ``n x n``, real; ``M`` nonsingular
        (not necessarily symmetric: fixed-frame matrices are not).
    dof_names
        Name of each coordinate of ``q`` (``"zeta_1c"``, ``"X"``), ``n`` distinct.
    labels
        Physical label of each coordinate name (``{"zeta_1c": "lag"}``); a name
        missing from the mapping labels by itself.
    rotor_speed
        ``Omega`` [rad/s] for ``frequency_per_rev``.
    weights
        Participation weights [kg, kg m^2]; default ``diag(M)``, which must then be
        positive.

    Returns
    -------
    Modes
        ``n_pairs + n_real`` modes, where ``2 n_pairs + n_real = 2 n``.

    Raises
    ------
    BearinglessError
        If a matrix is not real, square and finite, if ``M`` is singular, or if a
        weight is not positive.

    Notes
    -----
    The eigenvalues of the state matrix (:func:`state_matrix`, ``M`` inverted by one
    LU solve after the condition check) are found by LAPACK ``dgeev``, which returns
    complex eigenvalues of a real matrix in exactly conjugate pairs and real ones with
    zero imaginary part; the pair member with ``omega > 0`` represents the pair. The
    QZ algorithm on the pencil of :func:`first_order_form` gives the same eigenvalues
    (3.6e-12 relative on the nominal blade) at twice the cost. See :class:`Modes` for
    the participation and the labels.

    Examples
    --------
    >>> m = second_order_modes([[1.0]], [[0.2]], [[4.0]], ["x"])
    >>> round(m[0].omega**2 + m[0].sigma**2, 12)  # |s| = 2 rad/s
    4.0
    """
    M_ = _square("M", M)
    n = M_.shape[0]
    A = _state_matrix(M_, _square("C", C, n), _square("K", K, n))  # checks that M is nonsingular
    w = np.diag(M_).copy() if weights is None else weights
    try:
        s, V = np.linalg.eig(A)  # (which checks that A is finite)
    except np.linalg.LinAlgError:
        if not np.isfinite(A).all():  # as first_order_modes checks its A
            raise BearinglessError("A: has non-finite entries") from None
        raise
    keep = s.imag >= 0.0
    return modes_from_eigenvectors(
        s[keep],
        V[:n, keep],  # the displacements are the first n states
        dof_names=dof_names,
        weights=w,
        labels=labels,
        rotor_speed=rotor_speed,
    )


def first_order_modes(
    A: ArrayLike,
    *,
    displacement: Sequence[int] | NDArray[np.integer[Any]],
    dof_names: Sequence[str],
    weights: ArrayLike,
    E: ArrayLike | None = None,
    labels: Mapping[str, str] | None = None,
    rotor_speed: float | None = None,
) -> Modes:
    r"""Return the modes of ``E x' = A x`` (``E = I`` by default).

    Parameters
    ----------
    A
        State matrix, ``N x N``, real [1/s when ``E = I``].
    displacement
        Position in ``x`` of each named displacement coordinate (the dof map);
        the other states (velocities, aerodynamic states) carry no participation.
    dof_names
        Names of the displacement coordinates, one per entry of ``displacement``.
    weights
        Participation weights of the displacement coordinates [kg, kg m^2], positive.
    E
        Left-hand matrix, ``N x N``, nonsingular; ``None`` for the identity.
    labels
        Physical label of each coordinate name; see :func:`second_order_modes`.
    rotor_speed
        ``Omega`` [rad/s] for ``frequency_per_rev``.

    Returns
    -------
    Modes
        One mode per conjugate pair and per real eigenvalue.

    Raises
    ------
    BearinglessError
        On bad shapes, complex input, a singular ``E``, duplicate names or
        non-positive weights.

    Notes
    -----
    A mode whose eigenvector has no displacement content (an aerodynamic or
    other internal state alone) has zero participation and the label ``"state"``.
    """
    A_ = _square("A", A)
    N = A_.shape[0]
    if E is None:
        s, V = np.linalg.eig(A_)
    else:
        E_ = _square("E", E, N)
        _require_nonsingular("E", E_)
        s, V = scipy.linalg.eig(A_, E_)
    disp = np.asarray(displacement, dtype=np.intp)
    if disp.ndim != 1 or (disp.size and not 0 <= int(disp.min()) <= int(disp.max()) < N):
        raise BearinglessError(f"displacement = {disp.tolist()}: must be state indices in [0, {N})")
    keep = np.flatnonzero(s.imag >= 0.0)
    return modes_from_eigenvectors(
        s[keep],
        V[np.ix_(disp, keep)],
        dof_names=dof_names,
        weights=weights,
        labels=labels,
        rotor_speed=rotor_speed,
    )


def mixed_order_form(
    M: ArrayLike, C: ArrayLike, K: ArrayLike, first_order: Sequence[int] | NDArray[np.intp]
) -> tuple[FloatArray, FloatArray, NDArray[np.intp]]:
    r"""Return ``(A, E, displacement)`` of ``M q'' + C q' + K q = 0`` with first-order coordinates.

    Parameters
    ----------
    M, C, K
        ``n x n`` matrices; the rows and columns of ``M`` at ``first_order`` are zero
        (coordinates without inertia, such as the inflow states).
    first_order
        Indices of the first-order coordinates ``f``; the others ``s`` are second order.

    Returns
    -------
    A, E
        The pencil ``E x' = A x`` of the state ``x = (q_s, q_s', q_f)``.
    displacement
        Position in ``x`` of each coordinate of ``q`` (the dof map).

    Raises
    ------
    BearinglessError
        If ``M`` has inertia on a first-order coordinate or ``M_ss`` is singular.

    Notes
    -----
    .. math::

        \begin{bmatrix} I & 0 & 0 \\ 0 & M_{ss} & C_{sf} \\ 0 & 0 & C_{ff} \end{bmatrix}
        \dot x = -\begin{bmatrix} 0 & -I & 0 \\ K_{ss} & C_{ss} & K_{sf} \\
        K_{fs} & C_{fs} & K_{ff} \end{bmatrix} x

    ``C_ff`` may be singular (an inflow without apparent mass): the pencil then has
    infinite eigenvalues, which :func:`mixed_order_modes` drops; the finite ones are
    those of the statically condensed system.
    """
    M_ = _square("M", M)
    n = M_.shape[0]
    C_ = _square("C", C, n)
    K_ = _square("K", K, n)
    f = np.asarray(first_order, dtype=np.intp)
    s = np.setdiff1d(np.arange(n), f)
    scale = float(np.abs(M_).max(initial=0.0))
    if f.size and (np.abs(M_[f]).max() > 0.0 or np.abs(M_[:, f]).max() > 0.0):
        raise BearinglessError(
            f"M: first-order coordinates {f.tolist()} carry inertia (max |M| "
            f"{max(np.abs(M_[f]).max(), np.abs(M_[:, f]).max()):.3g} of {scale:.3g})"
        )
    _require_nonsingular("M_ss", M_[np.ix_(s, s)])
    ns, nf = s.size, f.size
    N = 2 * ns + nf
    A = np.zeros((N, N))
    E = np.zeros((N, N))
    v = slice(ns, 2 * ns)
    r = slice(2 * ns, N)
    E[:ns, :ns] = np.eye(ns)
    A[:ns, v] = np.eye(ns)
    E[v, v] = M_[np.ix_(s, s)]
    E[v, r] = C_[np.ix_(s, f)]
    E[r, v] = M_[np.ix_(f, s)]
    E[r, r] = C_[np.ix_(f, f)]
    for rows, eq in ((v, s), (r, f)):
        A[rows, :ns] = -K_[np.ix_(eq, s)]
        A[rows, v] = -C_[np.ix_(eq, s)]
        A[rows, r] = -K_[np.ix_(eq, f)]
    displacement = np.empty(n, dtype=np.intp)
    displacement[s] = np.arange(ns)
    displacement[f] = 2 * ns + np.arange(nf)
    return A, E, displacement


def finite_eigenpairs(A: FloatArray, E: FloatArray) -> tuple[ComplexArray, ComplexArray]:
    """Return the finite eigenvalues and eigenvectors of the pencil ``E x' = A x``.

    Parameters
    ----------
    A, E
        ``N x N`` real matrices; ``E`` may be singular.

    Returns
    -------
    s, V
        Eigenvalues and eigenvector columns, those with ``|alpha| < 1e12 |beta|
        max|A| / max|E|`` in QZ's homogeneous form ``s = alpha / beta`` (LAPACK
        ``dggev``); the others, from the null space of ``E``, are infinite.
    """
    (alpha, beta), V = scipy.linalg.eig(A, E, homogeneous_eigvals=True)
    bound = 1e12 * max(float(np.abs(A).max()), 1.0) / max(float(np.abs(E).max()), 1e-300)
    finite = np.abs(beta) * bound > np.abs(alpha)
    return alpha[finite] / beta[finite], V[:, finite]


def mixed_order_modes(
    M: ArrayLike,
    C: ArrayLike,
    K: ArrayLike,
    dof_names: Sequence[str],
    first_order: Sequence[int] | NDArray[np.intp],
    *,
    weights: ArrayLike,
    labels: Mapping[str, str] | None = None,
    rotor_speed: float | None = None,
) -> Modes:
    """Return the finite modes of a system with second- and first-order coordinates.

    Parameters
    ----------
    M, C, K
        ``n x n`` matrices, as :func:`mixed_order_form`.
    dof_names
        Names of the ``n`` coordinates.
    first_order
        Indices of the first-order coordinates.
    weights
        Participation weights of all ``n`` coordinates, positive.
    labels
        Physical label of each coordinate name.
    rotor_speed
        ``Omega`` [rad/s] for ``frequency_per_rev``.

    Returns
    -------
    Modes
        One mode per conjugate pair and real eigenvalue of the finite spectrum.

    Notes
    -----
    QZ (LAPACK ``dggev``) on the pencil of :func:`mixed_order_form`; eigenvalues with
    a vanishing ``beta`` (infinite, from a singular ``C_ff``) are dropped.
    """
    A, E, disp = mixed_order_form(M, C, K, first_order)
    s, V = finite_eigenpairs(A, E)
    keep = np.flatnonzero(s.imag >= 0.0)
    return modes_from_eigenvectors(
        s[keep],
        V[np.ix_(disp, keep)],
        dof_names=dof_names,
        weights=weights,
        labels=labels,
        rotor_speed=rotor_speed,
    )
