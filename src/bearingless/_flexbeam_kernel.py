r"""Compiled kernels of the flexbeam shooting method (numba, float64, no Python objects).

The public interface is :mod:`bearingless.flexbeam`; this module holds only the inner
loops that must run compiled to meet the speed target (one equilibrium plus its exact
tangent in well under 2 ms).

The initial-value problem along the flexbeam (undeformed arc length ``s`` [m], hub
components, [H79] "Flexbeam Equilibrium Deflections", steps 4-5):

.. math::
    m(s) = M_R - r(s) \times F, \qquad
    \kappa = D^{-1} C^T m, \qquad
    r' = C e_1 \left(1 + \frac{F \cdot C e_1}{EA}\right), \qquad
    C' = C [\kappa]_\times,

with ``r(0) = 0``, ``C(0) = C_hub_root``, ``D = diag(GJ, EI_flap, EI_lag)``. The state
``y = (r, C)`` has 12 components (``C`` row-major). An explicit Runge-Kutta scheme with a
fixed tableau integrates it on a given grid, and propagates with it the forward-mode
sensitivities ``Y = dy/dp`` with respect to the parameters ``p = (F, M_R)``: the
variational equations are integrated by the *same* stages, which is exactly the
derivative of the discrete map (explicit RK commutes with differentiation), so every
Jacobian below is exact for the discrete equations.

Symbols follow the docstring above: ``F`` tip force [N], ``MR`` internal moment at the
root [N m], ``C0`` = ``C_hub_root``, ``EA, GJ, EIf, EIl`` [N, N m^2].
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar, cast

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = [
    "RK4",
    "RK6",
    "RK8",
    "integrate",
    "newton_loads",
    "newton_pose",
]

_Fn = TypeVar("_Fn", bound=Callable[..., Any])
FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Number of components of the state ``(r, C)``.
N_STATE = 12
#: Newton status codes returned by the kernels.
CONVERGED, MAX_ITER, DIVERGED = 0, 1, 2


def _jit(fn: _Fn) -> _Fn:
    """Compile ``fn`` with numba (cached on disk), keeping its signature for mypy."""
    return cast(_Fn, njit(cache=True, nogil=True)(fn))


def _tableau(A: list[list[float]], b: list[float]) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Return ``(A, b, c)`` as float64 arrays, ``c`` the row sums of ``A``."""
    n = len(b)
    a = np.zeros((n, n))
    for i, row in enumerate(A):
        a[i, : len(row)] = row
    return a, np.array(b, dtype=float), a.sum(axis=1)


#: Classical 4-stage, order-4 Runge-Kutta (Kutta 1901).
RK4 = _tableau([[], [0.5], [0.0, 0.5], [0.0, 0.0, 1.0]], [1 / 6, 1 / 3, 1 / 3, 1 / 6])

#: Butcher's 7-stage, order-6 method (J. C. Butcher, J. Austral. Math. Soc. 4, 1964,
#: 179-194; also Butcher, *Numerical Methods for ODEs*, 3rd ed., 2016, Sec. 324).
RK6 = _tableau(
    [
        [],
        [1 / 3],
        [0.0, 2 / 3],
        [1 / 12, 1 / 3, -1 / 12],
        [-1 / 16, 9 / 8, -3 / 16, -3 / 8],
        [0.0, 9 / 8, -3 / 8, -3 / 4, 1 / 2],
        [9 / 44, -9 / 11, 63 / 44, 18 / 11, 0.0, -16 / 11],
    ],
    [11 / 120, 0.0, 27 / 40, 27 / 40, -4 / 15, -4 / 15, 11 / 120],
)

#: The 12-stage, order-8 propagating method of DOP853 (Hairer, Norsett and Wanner,
#: *Solving ODEs I*, 2nd ed., 1993, Sec. II.10), used here with fixed steps.
RK8 = _tableau(
    [
        [],
        [5.26001519587677318785587544488e-2],
        [1.97250569845378994544595329183e-2, 5.91751709536136983633785987549e-2],
        [2.95875854768068491816892993775e-2, 0.0, 8.87627564304205475450678981324e-2],
        [
            2.41365134159266685502369798665e-1,
            0.0,
            -8.84549479328286085344864962717e-1,
            9.24834003261792003115737966543e-1,
        ],
        [
            3.7037037037037037037037037037e-2,
            0.0,
            0.0,
            1.70828608729473871279604482173e-1,
            1.25467687566822425016691814123e-1,
        ],
        [
            3.7109375e-2,
            0.0,
            0.0,
            1.70252211019544039314978060272e-1,
            6.02165389804559606850219397283e-2,
            -1.7578125e-2,
        ],
        [
            3.70920001185047927108779319836e-2,
            0.0,
            0.0,
            1.70383925712239993810214054705e-1,
            1.07262030446373284651809199168e-1,
            -1.53194377486244017527936158236e-2,
            8.27378916381402288758473766002e-3,
        ],
        [
            6.24110958716075717114429577812e-1,
            0.0,
            0.0,
            -3.36089262944694129406857109825,
            -8.68219346841726006818189891453e-1,
            2.75920996994467083049415600797e1,
            2.01540675504778934086186788979e1,
            -4.34898841810699588477366255144e1,
        ],
        [
            4.77662536438264365890433908527e-1,
            0.0,
            0.0,
            -2.48811461997166764192642586468,
            -5.90290826836842996371446475743e-1,
            2.12300514481811942347288949897e1,
            1.52792336328824235832596922938e1,
            -3.32882109689848629194453265587e1,
            -2.03312017085086261358222928593e-2,
        ],
        [
            -9.3714243008598732571704021658e-1,
            0.0,
            0.0,
            5.18637242884406370830023853209,
            1.09143734899672957818500254654,
            -8.14978701074692612513997267357,
            -1.85200656599969598641566180701e1,
            2.27394870993505042818970056734e1,
            2.49360555267965238987089396762,
            -3.0467644718982195003823669022,
        ],
        [
            2.27331014751653820792359768449,
            0.0,
            0.0,
            -1.05344954667372501984066689879e1,
            -2.00087205822486249909675718444,
            -1.79589318631187989172765950534e1,
            2.79488845294199600508499808837e1,
            -2.85899827713502369474065508674,
            -8.87285693353062954433549289258,
            1.23605671757943030647266201528e1,
            6.43392746015763530355970484046e-1,
        ],
    ],
    [
        5.42937341165687622380535766363e-2,
        0.0,
        0.0,
        0.0,
        0.0,
        4.45031289275240888144113950566,
        1.89151789931450038304281599044,
        -5.8012039600105847814672114227,
        3.1116436695781989440891606237e-1,
        -1.52160949662516078556178806805e-1,
        2.01365400804030348374776537501e-1,
        4.47106157277725905176885569043e-2,
    ],
)


@_jit
def _rhs(
    y: FloatArray,
    Y: FloatArray,
    F: FloatArray,
    MR: FloatArray,
    P: FloatArray,
    iEA: float,
    iGJ: float,
    iEIf: float,
    iEIl: float,
    f: FloatArray,
    fY: FloatArray,
) -> None:
    """Evaluate ``f = y'`` and ``fY = (dy/dp)'`` for the directions in the columns of ``P``.

    ``P`` (6, nd) holds the parameter direction ``(dF, dM_R)`` of each row of ``Y`` (nd, 12);
    ``iEA, iGJ, iEIf, iEIl`` are the compliances ``1/EA`` [1/N] and ``1/EI`` [1/(N m^2)].
    """
    r0, r1, r2 = y[0], y[1], y[2]
    c00, c01, c02 = y[3], y[4], y[5]
    c10, c11, c12 = y[6], y[7], y[8]
    c20, c21, c22 = y[9], y[10], y[11]
    F0, F1, F2 = F[0], F[1], F[2]
    # internal moment about r(s): m = M_R - r x F  (tip loads only, [H79] step 3)
    m0 = MR[0] - (r1 * F2 - r2 * F1)
    m1 = MR[1] - (r2 * F0 - r0 * F2)
    m2 = MR[2] - (r0 * F1 - r1 * F0)
    # material curvature k = D^-1 C^T m
    k0 = (c00 * m0 + c10 * m1 + c20 * m2) * iGJ
    k1 = (c01 * m0 + c11 * m1 + c21 * m2) * iEIf
    k2 = (c02 * m0 + c12 * m1 + c22 * m2) * iEIl
    ext = 1.0 + (F0 * c00 + F1 * c10 + F2 * c20) * iEA
    f[0] = c00 * ext
    f[1] = c10 * ext
    f[2] = c20 * ext
    # C' = C [k]x, column by column: C (k x e_b)
    f[3] = c01 * k2 - c02 * k1
    f[4] = -c00 * k2 + c02 * k0
    f[5] = c00 * k1 - c01 * k0
    f[6] = c11 * k2 - c12 * k1
    f[7] = -c10 * k2 + c12 * k0
    f[8] = c10 * k1 - c11 * k0
    f[9] = c21 * k2 - c22 * k1
    f[10] = -c20 * k2 + c22 * k0
    f[11] = c20 * k1 - c21 * k0
    for j in range(Y.shape[0]):
        dF0, dF1, dF2 = P[0, j], P[1, j], P[2, j]
        dr0, dr1, dr2 = Y[j, 0], Y[j, 1], Y[j, 2]
        d00, d01, d02 = Y[j, 3], Y[j, 4], Y[j, 5]
        d10, d11, d12 = Y[j, 6], Y[j, 7], Y[j, 8]
        d20, d21, d22 = Y[j, 9], Y[j, 10], Y[j, 11]
        # dm = dM_R - dr x F - r x dF
        dm0 = P[3, j] - (dr1 * F2 - dr2 * F1) - (r1 * dF2 - r2 * dF1)
        dm1 = P[4, j] - (dr2 * F0 - dr0 * F2) - (r2 * dF0 - r0 * dF2)
        dm2 = P[5, j] - (dr0 * F1 - dr1 * F0) - (r0 * dF1 - r1 * dF0)
        dk0 = (d00 * m0 + d10 * m1 + d20 * m2 + c00 * dm0 + c10 * dm1 + c20 * dm2) * iGJ
        dk1 = (d01 * m0 + d11 * m1 + d21 * m2 + c01 * dm0 + c11 * dm1 + c21 * dm2) * iEIf
        dk2 = (d02 * m0 + d12 * m1 + d22 * m2 + c02 * dm0 + c12 * dm1 + c22 * dm2) * iEIl
        dext = (dF0 * c00 + dF1 * c10 + dF2 * c20 + F0 * d00 + F1 * d10 + F2 * d20) * iEA
        fY[j, 0] = d00 * ext + c00 * dext
        fY[j, 1] = d10 * ext + c10 * dext
        fY[j, 2] = d20 * ext + c20 * dext
        fY[j, 3] = d01 * k2 - d02 * k1 + c01 * dk2 - c02 * dk1
        fY[j, 4] = -d00 * k2 + d02 * k0 - c00 * dk2 + c02 * dk0
        fY[j, 5] = d00 * k1 - d01 * k0 + c00 * dk1 - c01 * dk0
        fY[j, 6] = d11 * k2 - d12 * k1 + c11 * dk2 - c12 * dk1
        fY[j, 7] = -d10 * k2 + d12 * k0 - c10 * dk2 + c12 * dk0
        fY[j, 8] = d10 * k1 - d11 * k0 + c10 * dk1 - c11 * dk0
        fY[j, 9] = d21 * k2 - d22 * k1 + c21 * dk2 - c22 * dk1
        fY[j, 10] = -d20 * k2 + d22 * k0 - c20 * dk2 + c22 * dk0
        fY[j, 11] = d20 * k1 - d21 * k0 + c20 * dk1 - c21 * dk0


@_jit
def integrate(
    nodes: FloatArray,
    seg: IntArray,
    st: FloatArray,
    tab: FloatArray,
    A: FloatArray,
    b: FloatArray,
    c: FloatArray,
    C0: FloatArray,
    F: FloatArray,
    MR: FloatArray,
    P: FloatArray,
    ys: FloatArray,
    Y: FloatArray,
) -> None:
    """Integrate the state and its sensitivities from the clamped root to the tip.

    Parameters
    ----------
    nodes
        Grid ``s_0 = 0 < ... < s_n = l`` [m]; every table station is a node.
    seg
        For each step, the index of the table interval that contains it.
    st, tab
        Table stations [m] and stiffnesses ``(EA, GJ, EI_flap, EI_lag)`` at them
        [N, N m^2], linearly interpolated at the stage points.
    A, b, c
        Explicit Runge-Kutta tableau.
    C0
        ``C_hub_root`` [-].
    F, MR
        Tip force [N] and internal moment at the root [N m], hub components.
    P
        (6, nd) parameter directions ``(dF, dM_R)`` to differentiate along.
    ys
        Output (n + 1, 12): the state ``(r, C)`` at the nodes.
    Y
        Output (nd, 12): ``d(r, C)/dp`` at the tip along the columns of ``P``.
    """
    ns = b.shape[0]
    nd = P.shape[1]
    K = np.empty((ns, N_STATE))
    KY = np.empty((ns, nd, N_STATE))
    yt = np.empty(N_STATE)
    Yt = np.empty((nd, N_STATE))
    y = np.zeros(N_STATE)
    for a in range(3):
        for q in range(3):
            y[3 + 3 * a + q] = C0[a, q]
    Y[:, :] = 0.0
    ys[0, :] = y
    for i in range(nodes.shape[0] - 1):
        s0 = nodes[i]
        h = nodes[i + 1] - s0
        g = seg[i]
        w0 = st[g]
        dw = st[g + 1] - w0
        for j in range(ns):
            yt[:] = y
            Yt[:, :] = Y
            for q in range(j):
                aq = A[j, q]
                if aq != 0.0:
                    ha = h * aq
                    for e in range(N_STATE):
                        yt[e] += ha * K[q, e]
                    for d in range(nd):
                        for e in range(N_STATE):
                            Yt[d, e] += ha * KY[q, d, e]
            # stiffnesses at the stage point, linear between table stations
            t = (s0 + c[j] * h - w0) / dw
            EA = tab[g, 0] + t * (tab[g + 1, 0] - tab[g, 0])
            GJ = tab[g, 1] + t * (tab[g + 1, 1] - tab[g, 1])
            EIf = tab[g, 2] + t * (tab[g + 1, 2] - tab[g, 2])
            EIl = tab[g, 3] + t * (tab[g + 1, 3] - tab[g, 3])
            _rhs(yt, Yt, F, MR, P, 1.0 / EA, 1.0 / GJ, 1.0 / EIf, 1.0 / EIl, K[j], KY[j])
        for j in range(ns):
            bj = b[j]
            if bj != 0.0:
                hb = h * bj
                for e in range(N_STATE):
                    y[e] += hb * K[j, e]
                for d in range(nd):
                    for e in range(N_STATE):
                        Y[d, e] += hb * KY[j, d, e]
        ys[i + 1, :] = y


@_jit
def _log_so3(R: FloatArray, out: FloatArray) -> None:
    """Write the rotation vector ``phi`` with ``exp([phi]x) = R``, ``|phi| <= pi``."""
    ct = 0.5 * (R[0, 0] + R[1, 1] + R[2, 2] - 1.0)
    ct = min(1.0, max(-1.0, ct))
    th = np.arccos(ct)
    v0 = 0.5 * (R[2, 1] - R[1, 2])
    v1 = 0.5 * (R[0, 2] - R[2, 0])
    v2 = 0.5 * (R[1, 0] - R[0, 1])
    if th < 1e-6:
        f = 1.0 + th * th / 6.0
        out[0], out[1], out[2] = f * v0, f * v1, f * v2
    elif np.pi - th > 1e-6:
        f = th / np.sin(th)
        out[0], out[1], out[2] = f * v0, f * v1, f * v2
    else:
        k = 0
        for q in range(1, 3):
            if R[q, q] > R[k, k]:
                k = q
        bkk = np.sqrt(0.5 * (R[k, k] + 1.0))
        s = 1.0
        ax = np.empty(3)
        for q in range(3):
            ax[q] = 0.5 * (R[q, k] + R[k, q]) / (2.0 * bkk) if q != k else bkk
        if ax[0] * v0 + ax[1] * v1 + ax[2] * v2 < 0.0:
            s = -1.0
        for q in range(3):
            out[q] = s * th * ax[q]


@_jit
def _dlog_inv_left(phi: FloatArray, out: FloatArray) -> None:
    r"""Write :math:`J_l^{-1}(\phi)`: ``dphi = J_l^-1 dpsi`` when ``dR = [dpsi]x R``."""
    t2 = phi[0] ** 2 + phi[1] ** 2 + phi[2] ** 2
    if t2 < 1e-8:
        g = 1.0 / 12.0 + t2 / 720.0
    else:
        th = np.sqrt(t2)
        g = (1.0 - 0.5 * th * np.sin(th) / (1.0 - np.cos(th))) / t2
    S = np.zeros((3, 3))
    S[0, 1], S[0, 2], S[1, 2] = -phi[2], phi[1], -phi[0]
    S[1, 0], S[2, 0], S[2, 1] = phi[2], -phi[1], phi[0]
    for a in range(3):
        for q in range(3):
            SS = S[a, 0] * S[0, q] + S[a, 1] * S[1, q] + S[a, 2] * S[2, q]
            out[a, q] = (1.0 if a == q else 0.0) - 0.5 * S[a, q] + g * SS


@_jit
def _cross(u: FloatArray, v: FloatArray, out: FloatArray) -> None:
    """Write ``u x v``."""
    out[0] = u[1] * v[2] - u[2] * v[1]
    out[1] = u[2] * v[0] - u[0] * v[2]
    out[2] = u[0] * v[1] - u[1] * v[0]


@_jit
def newton_loads(
    nodes: FloatArray,
    seg: IntArray,
    st: FloatArray,
    tab: FloatArray,
    A: FloatArray,
    b: FloatArray,
    c: FloatArray,
    C0: FloatArray,
    F: FloatArray,
    M: FloatArray,
    MR: FloatArray,
    scale: float,
    tol: float,
    max_iter: int,
    ys: FloatArray,
    Y: FloatArray,
) -> tuple[int, float, int]:
    r"""Newton on the root moment for dead tip loads; ``MR`` is updated in place.

    Residual :math:`R(M_R) = M_R - r_{tip}(M_R) \times F - M` [N m], Jacobian
    :math:`I + [F]_\times \partial r_{tip}/\partial M_R`; a step that increases
    ``|R|`` is halved (at most 10 times). ``scale`` [1/(N m)] makes ``|R|`` a
    nondimensional residual compared with ``tol``. On convergence the state at the
    nodes is in ``ys`` and the full sensitivity ``d(r, C)/d(F, M_R)`` in ``Y`` (12, 6).

    Returns
    -------
    tuple
        ``(iterations, residual, status)``, status ``CONVERGED``, ``MAX_ITER`` or
        ``DIVERGED``.
    """
    n = nodes.shape[0] - 1
    P3 = np.zeros((6, 3))
    for q in range(3):
        P3[3 + q, q] = 1.0
    Y3 = np.empty((3, N_STATE))
    R = np.empty(3)
    rxF = np.empty(3)
    MR_old = MR.copy()
    step = np.zeros(3)
    J = np.empty((3, 3))
    res_old = np.inf
    halvings = 0
    iters = 0
    status = MAX_ITER
    res = np.inf
    while True:
        integrate(nodes, seg, st, tab, A, b, c, C0, F, MR, P3, ys, Y3)
        _cross(ys[n, 0:3], F, rxF)
        res = 0.0
        for q in range(3):
            R[q] = MR[q] - rxF[q] - M[q]
            res = max(res, abs(R[q]) * scale)
        if not np.isfinite(res):
            res = np.inf
        if res <= tol:
            status = CONVERGED
            break
        if iters >= max_iter:
            break
        iters += 1
        if res >= res_old:
            # the full step made things worse: backtrack along it
            halvings += 1
            if halvings > 10:
                status = DIVERGED
                break
            for q in range(3):
                step[q] *= 0.5
                MR[q] = MR_old[q] + step[q]
            continue
        halvings = 0
        res_old = res
        # J = I + [F]x dr_tip/dM_R
        for a in range(3):
            for q in range(3):
                J[a, q] = 0.0
            J[a, a] = 1.0
        for q in range(3):
            J[0, q] += F[1] * Y3[q, 2] - F[2] * Y3[q, 1]
            J[1, q] += F[2] * Y3[q, 0] - F[0] * Y3[q, 2]
            J[2, q] += F[0] * Y3[q, 1] - F[1] * Y3[q, 0]
        step[:] = np.linalg.solve(J, -R)
        MR_old[:] = MR
        for q in range(3):
            MR[q] += step[q]
    if status == CONVERGED:
        # the converged evaluation has d/dM_R; add d/dF at the same point
        Y[3:6, :] = Y3
        integrate(nodes, seg, st, tab, A, b, c, C0, F, MR, np.eye(6)[:, 0:3], ys, Y3)
        Y[0:3, :] = Y3
    return iters, res, status


@_jit
def pose_jacobian(y_tip: FloatArray, Y: FloatArray, G: FloatArray) -> None:
    r"""Write ``G = d(u, phi)/d(F, M_R)`` from the tip state and sensitivities ``Y`` (nd, 12).

    ``u`` rows are ``dr_tip``; ``phi`` rows are :math:`\mathrm{unskew}(dC\, C^T)`, the
    hub-frame rotation increment of the tip (antisymmetric part, exact when ``C`` is
    orthogonal).
    """
    for j in range(Y.shape[0]):
        W = np.zeros((3, 3))
        for a in range(3):
            for q in range(3):
                for e in range(3):
                    W[a, q] += Y[j, 3 + 3 * a + e] * y_tip[3 + 3 * q + e]
        G[0, j] = Y[j, 0]
        G[1, j] = Y[j, 1]
        G[2, j] = Y[j, 2]
        G[3, j] = 0.5 * (W[2, 1] - W[1, 2])
        G[4, j] = 0.5 * (W[0, 2] - W[2, 0])
        G[5, j] = 0.5 * (W[1, 0] - W[0, 1])


@_jit
def newton_pose(
    nodes: FloatArray,
    seg: IntArray,
    st: FloatArray,
    tab: FloatArray,
    A: FloatArray,
    b: FloatArray,
    c: FloatArray,
    C0: FloatArray,
    r_target: FloatArray,
    C_target: FloatArray,
    p: FloatArray,
    tol: float,
    max_iter: int,
    ys: FloatArray,
    Y: FloatArray,
) -> tuple[int, float, int]:
    r"""Newton on ``p = (F, M_R)`` so that the tip reaches a pose; ``p`` is updated in place.

    Residual ``((r_tip - r_target) / l, log(C_hub_tip C_target^T))`` [-], with
    ``C_target`` the target ``C_hub_tip`` and ``l = nodes[-1]``; the rotation rows of
    the Jacobian carry :math:`J_l^{-1}` of the logarithm, so the iteration is exact
    Newton even for a large rotation residual. Returns ``(iterations, residual,
    status)`` as :func:`newton_loads`; ``ys`` and ``Y`` (6, 12) hold the last
    evaluation.
    """
    n = nodes.shape[0] - 1
    length = nodes[n]
    P6 = np.eye(6)
    R = np.empty(6)
    G = np.empty((6, 6))
    Jinv = np.empty((3, 3))
    rho = np.empty(3)
    Cn = np.empty((3, 3))
    p_old = p.copy()
    step = np.zeros(6)
    res_old = np.inf
    halvings = 0
    iters = 0
    status = MAX_ITER
    res = np.inf
    while True:
        integrate(nodes, seg, st, tab, A, b, c, C0, p[0:3], p[3:6], P6, ys, Y)
        for a in range(3):
            for q in range(3):
                Cn[a, q] = ys[n, 3 + 3 * a + q]
        _log_so3(Cn @ C_target.T, rho)
        res = 0.0
        for q in range(3):
            R[q] = (ys[n, q] - r_target[q]) / length
            R[3 + q] = rho[q]
            res = max(res, abs(R[q]), abs(rho[q]))
        if not np.isfinite(res):
            res = np.inf
        if res <= tol:
            status = CONVERGED
            break
        if iters >= max_iter:
            break
        iters += 1
        if res >= res_old:
            halvings += 1
            if halvings > 10:
                status = DIVERGED
                break
            for q in range(6):
                step[q] *= 0.5
                p[q] = p_old[q] + step[q]
            continue
        halvings = 0
        res_old = res
        pose_jacobian(ys[n], Y, G)
        _dlog_inv_left(rho, Jinv)
        for q in range(3):
            G[q, :] /= length
        for j in range(6):
            g0, g1, g2 = G[3, j], G[4, j], G[5, j]
            for q in range(3):
                G[3 + q, j] = Jinv[q, 0] * g0 + Jinv[q, 1] * g1 + Jinv[q, 2] * g2
        step[:] = np.linalg.solve(G, -R)
        p_old[:] = p
        for q in range(6):
            p[q] += step[q]
    return iters, res, status
