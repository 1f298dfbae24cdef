r"""Compiled kernels of the flexbeam (numba, float64, no Python objects).

In the order of this file: the integration along the beam, the rotation helpers, and
the multiple-shooting equations built on both. They share one file because numba's disk
cache is keyed on the file of each function: a caller in another file would keep its
compiled copy of a kernel changed here.

**Integration along the beam.** The initial-value problem along the flexbeam
(undeformed arc length ``s`` [m], hub components, [H79] "Flexbeam Equilibrium
Deflections", steps 4-5), with the tip force ``F`` constant along the massless beam:

.. math::
    \kappa = D^{-1} C^T m, \qquad
    r' = C e_1 \left(1 + \frac{F \cdot C e_1}{EA}\right), \qquad
    C' = C [\kappa]_\times, \qquad
    m' = F \times r',

``D = diag(GJ, EI_flap, EI_lag)``, ``m`` the internal moment about ``r(s)``; so
``m(s) = M_R - r(s) \times F``, an invariant that an explicit Runge-Kutta scheme keeps
exactly (it is linear). The state ``y = (r, C, m)`` has 15 components (``C``
row-major). The scheme integrates with it the forward-mode sensitivities ``dy/dp`` by
the *same* stages: that is exactly the derivative of the discrete map (explicit RK
commutes with differentiation), so the Jacobians built on it are exact for the
discrete equations (``docs/theory.md`` §4.3-4.4).

**Multiple-shooting equations** (``docs/theory.md`` §4.2, "Multiple shooting"). The grid
is cut into ``S`` segments; the unknowns are the root moment ``m_0 = M_R``, the state
``(r_i, C_i, m_i)`` at each interior segment node (the rotation updated
multiplicatively, ``C_i <- exp([dtheta]x) C_i``) and, for a prescribed pose, ``F``; the
residuals are the continuity of ``(r, C, m)`` at the interior nodes and the tip
condition (the tip moment for dead loads, the tip pose otherwise). Each segment is
integrated with its exact sensitivities to ``(theta_i, m_i, F)``, so the Jacobian is
exact for the discrete equations and so is the tip stiffness obtained from it by the
implicit function theorem. ``S = 1`` is plain shooting from the root; more segments
keep Newton's basin wide when tension makes the problem stiff (modes ``exp(+-k s)``,
``k = sqrt(T/EI)``). ``cm = l / EI_min`` [1/(N m)] turns moments into rotations for the
scaled residuals.

The Newton loops that drive these are :class:`bearingless.flexbeam.shooting.Shooting`'s,
a few numpy calls per iteration: small compiled entries compile in seconds, where one
compiled Newton loop inlining them all took half a minute. The exception is the blade
equilibrium's call, a one-segment pose from a neighbour with its stiffness, solved in
one compiled call (:func:`warm_pose`: the same steps as the Python path, which remains
for everything else); it calls the other kernels with the argument types of the Python
path, so that their compiled versions serve and only its own body is compiled.

Symbols: ``F`` tip force [N], ``C0`` = ``C_hub_root``, ``EA, GJ, EIf, EIl`` [N, N m^2]
and their reciprocals ``iEA, ...``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..jit import jit

__all__ = [
    "CONVERGED",
    "DIVERGED",
    "LOADS",
    "MAX_ITER",
    "NOT_WARM",
    "N_DIR",
    "N_STATE",
    "POSE",
    "RK4",
    "RK6",
    "RK8",
    "ROTATION_TOL",
    "ROTATION_TOL_DIAGONAL",
    "apply_step",
    "assemble",
    "integrate",
    "integrate_segments",
    "neighbour_start",
    "node_column",
    "stage_compliances",
    "stiffness_rows",
    "tip_residual",
    "warm_pose",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

# --------------------------------------------------------------------------- integration

#: Components of the state ``(r, C, m)``.
N_STATE = 15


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


@jit
def _rhs(
    y: FloatArray,
    Y: FloatArray,
    F: FloatArray,
    P: FloatArray,
    iEA: float,
    iGJ: float,
    iEIf: float,
    iEIl: float,
    f: FloatArray,
    fY: FloatArray,
) -> None:
    """Evaluate ``f = y'`` and ``fY = (dy/dp)'`` for the sensitivity rows of ``Y`` (nd, 15).

    ``P`` (3, nd) holds the force direction ``dF`` of each row of ``Y``; ``iEA, iGJ,
    iEIf, iEIl`` are the compliances ``1/EA`` [1/N] and ``1/EI`` [1/(N m^2)].
    """
    k0, k1, k2, ext = _rhs_state(y, F, iEA, iGJ, iEIf, iEIl, f)
    c00, c01, c02 = y[3], y[4], y[5]
    c10, c11, c12 = y[6], y[7], y[8]
    c20, c21, c22 = y[9], y[10], y[11]
    m0, m1, m2 = y[12], y[13], y[14]
    F0, F1, F2 = F[0], F[1], F[2]
    t0, t1, t2 = f[0], f[1], f[2]
    for j in range(Y.shape[0]):
        dF0, dF1, dF2 = P[0, j], P[1, j], P[2, j]
        d00, d01, d02 = Y[j, 3], Y[j, 4], Y[j, 5]
        d10, d11, d12 = Y[j, 6], Y[j, 7], Y[j, 8]
        d20, d21, d22 = Y[j, 9], Y[j, 10], Y[j, 11]
        dm0, dm1, dm2 = Y[j, 12], Y[j, 13], Y[j, 14]
        dk0 = (d00 * m0 + d10 * m1 + d20 * m2 + c00 * dm0 + c10 * dm1 + c20 * dm2) * iGJ
        dk1 = (d01 * m0 + d11 * m1 + d21 * m2 + c01 * dm0 + c11 * dm1 + c21 * dm2) * iEIf
        dk2 = (d02 * m0 + d12 * m1 + d22 * m2 + c02 * dm0 + c12 * dm1 + c22 * dm2) * iEIl
        dext = (dF0 * c00 + dF1 * c10 + dF2 * c20 + F0 * d00 + F1 * d10 + F2 * d20) * iEA
        dt0 = d00 * ext + c00 * dext
        dt1 = d10 * ext + c10 * dext
        dt2 = d20 * ext + c20 * dext
        fY[j, 0], fY[j, 1], fY[j, 2] = dt0, dt1, dt2
        fY[j, 3] = d01 * k2 - d02 * k1 + c01 * dk2 - c02 * dk1
        fY[j, 4] = -d00 * k2 + d02 * k0 - c00 * dk2 + c02 * dk0
        fY[j, 5] = d00 * k1 - d01 * k0 + c00 * dk1 - c01 * dk0
        fY[j, 6] = d11 * k2 - d12 * k1 + c11 * dk2 - c12 * dk1
        fY[j, 7] = -d10 * k2 + d12 * k0 - c10 * dk2 + c12 * dk0
        fY[j, 8] = d10 * k1 - d11 * k0 + c10 * dk1 - c11 * dk0
        fY[j, 9] = d21 * k2 - d22 * k1 + c21 * dk2 - c22 * dk1
        fY[j, 10] = -d20 * k2 + d22 * k0 - c20 * dk2 + c22 * dk0
        fY[j, 11] = d20 * k1 - d21 * k0 + c20 * dk1 - c21 * dk0
        fY[j, 12] = dF1 * t2 - dF2 * t1 + F1 * dt2 - F2 * dt1
        fY[j, 13] = dF2 * t0 - dF0 * t2 + F2 * dt0 - F0 * dt2
        fY[j, 14] = dF0 * t1 - dF1 * t0 + F0 * dt1 - F1 * dt0


@jit
def integrate(
    nodes: FloatArray,
    seg: IntArray,
    st: FloatArray,
    tab: FloatArray,
    A: FloatArray,
    b: FloatArray,
    c: FloatArray,
    i0: int,
    i1: int,
    y: FloatArray,
    F: FloatArray,
    Y: FloatArray,
    P: FloatArray,
    ys: FloatArray,
) -> None:
    """Integrate the state and its sensitivities from node ``i0`` to node ``i1``.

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
    i0, i1
        First and last node of the segment.
    y
        (15,) state ``(r, C, m)`` at node ``i0``, overwritten with the state at ``i1``.
    F
        Tip force [N], hub components.
    Y
        (nd, 15) sensitivities at ``i0``, overwritten with those at ``i1``.
    P
        (3, nd) force direction ``dF`` of each sensitivity row.
    ys
        (n + 1, 15) output: the state at nodes ``i0 .. i1``.
    """
    _integrate(nodes, stage_compliances(nodes, seg, st, tab, c), A, b, i0, i1, y, F, Y, P, ys)


@jit
def stage_compliances(
    nodes: FloatArray, seg: IntArray, st: FloatArray, tab: FloatArray, c: FloatArray
) -> FloatArray:
    """Return the compliances at every stage point of every step, shape (n, stages, 4).

    ``1/EA, 1/GJ, 1/EI_flap, 1/EI_lag`` [1/N, 1/(N m^2)], the stiffness table linearly
    interpolated at ``s_i + c_j h_i`` (arguments as :func:`integrate`): the same numbers
    whichever state is integrated, so a grid computes them once for its tableau.
    """
    n = nodes.shape[0] - 1
    ns = c.shape[0]
    out = np.empty((n, ns, 4))
    for i in range(n):
        s0 = nodes[i]
        h = nodes[i + 1] - s0
        g = seg[i]
        w0 = st[g]
        dw = st[g + 1] - w0
        for j in range(ns):
            # stiffnesses at the stage point, linear between table stations
            t = (s0 + c[j] * h - w0) / dw
            for k in range(4):
                out[i, j, k] = 1.0 / (tab[g, k] + t * (tab[g + 1, k] - tab[g, k]))
    return out


@jit
def _rhs_state(
    y: FloatArray, F: FloatArray, iEA: float, iGJ: float, iEIf: float, iEIl: float, f: FloatArray
) -> tuple[float, float, float, float]:
    """Evaluate ``f = y'`` alone; return the material curvature ``k`` and ``1 + N/EA``.

    ``iEA, iGJ, iEIf, iEIl`` are the compliances ``1/EA`` [1/N] and ``1/EI`` [1/(N m^2)].
    The state part of :func:`_rhs`, which calls it and differentiates from its results.
    """
    c00, c01, c02 = y[3], y[4], y[5]
    c10, c11, c12 = y[6], y[7], y[8]
    c20, c21, c22 = y[9], y[10], y[11]
    m0, m1, m2 = y[12], y[13], y[14]
    F0, F1, F2 = F[0], F[1], F[2]
    # material curvature k = D^-1 C^T m
    k0 = (c00 * m0 + c10 * m1 + c20 * m2) * iGJ
    k1 = (c01 * m0 + c11 * m1 + c21 * m2) * iEIf
    k2 = (c02 * m0 + c12 * m1 + c22 * m2) * iEIl
    ext = 1.0 + (F0 * c00 + F1 * c10 + F2 * c20) * iEA
    t0, t1, t2 = c00 * ext, c10 * ext, c20 * ext
    f[0], f[1], f[2] = t0, t1, t2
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
    # m' = F x r'
    f[12] = F1 * t2 - F2 * t1
    f[13] = F2 * t0 - F0 * t2
    f[14] = F0 * t1 - F1 * t0
    return k0, k1, k2, ext


@jit
def _integrate_state(
    nodes: FloatArray,
    comp: FloatArray,
    A: FloatArray,
    b: FloatArray,
    i0: int,
    i1: int,
    y: FloatArray,
    F: FloatArray,
    ys: FloatArray,
) -> None:
    """Integrate as :func:`_integrate` without sensitivities: the same state, bit for bit.

    A quarter less time than the general loop with no directions (measured), for the
    chord steps that integrate the state alone.
    """
    ns = b.shape[0]
    K = np.empty((ns, N_STATE))
    yt = np.empty(N_STATE)
    ys[i0, :] = y
    for i in range(i0, i1):
        h = nodes[i + 1] - nodes[i]
        for j in range(ns):
            yt[:] = y
            for q in range(j):
                aq = A[j, q]
                if aq != 0.0:
                    ha = h * aq
                    for e in range(N_STATE):
                        yt[e] += ha * K[q, e]
            cj = comp[i, j]
            _rhs_state(yt, F, cj[0], cj[1], cj[2], cj[3], K[j])
        for j in range(ns):
            bj = b[j]
            if bj != 0.0:
                hb = h * bj
                for e in range(N_STATE):
                    y[e] += hb * K[j, e]
        ys[i + 1, :] = y


@jit
def _integrate(
    nodes: FloatArray,
    comp: FloatArray,
    A: FloatArray,
    b: FloatArray,
    i0: int,
    i1: int,
    y: FloatArray,
    F: FloatArray,
    Y: FloatArray,
    P: FloatArray,
    ys: FloatArray,
) -> None:
    """Integrate as :func:`integrate`, the compliances at the stage points given.

    ``comp`` (n, stages, 4) from :func:`stage_compliances`.
    """
    ns = b.shape[0]
    nd = Y.shape[0]
    if nd == 0:
        _integrate_state(nodes, comp, A, b, i0, i1, y, F, ys)
        return
    K = np.empty((ns, N_STATE))
    KY = np.empty((ns, nd, N_STATE))
    yt = np.empty(N_STATE)
    Yt = np.empty((nd, N_STATE))
    # the sensitivities as flat views: one contiguous loop per stage combination,
    # which the compiler vectorizes (the same operations in the same order)
    nf = nd * N_STATE
    Yf, Ytf, KYf = Y.reshape(nf), Yt.reshape(nf), KY.reshape((ns, nf))
    ys[i0, :] = y
    for i in range(i0, i1):
        h = nodes[i + 1] - nodes[i]
        for j in range(ns):
            yt[:] = y
            Ytf[:] = Yf
            for q in range(j):
                aq = A[j, q]
                if aq != 0.0:
                    ha = h * aq
                    for e in range(N_STATE):
                        yt[e] += ha * K[q, e]
                    for e in range(nf):
                        Ytf[e] += ha * KYf[q, e]
            cj = comp[i, j]
            _rhs(yt, Yt, F, P, cj[0], cj[1], cj[2], cj[3], K[j], KY[j])
        for j in range(ns):
            bj = b[j]
            if bj != 0.0:
                hb = h * bj
                for e in range(N_STATE):
                    y[e] += hb * K[j, e]
                for e in range(nf):
                    Yf[e] += hb * KYf[j, e]
        ys[i + 1, :] = y


# --------------------------------------------------------------------------- rotations


@jit
def _skew_into(v: FloatArray, out: FloatArray) -> None:
    """Write ``[v]x``."""
    out[0, 0], out[0, 1], out[0, 2] = 0.0, -v[2], v[1]
    out[1, 0], out[1, 1], out[1, 2] = v[2], 0.0, -v[0]
    out[2, 0], out[2, 1], out[2, 2] = -v[1], v[0], 0.0


@jit
def _exp_so3(v: FloatArray, out: FloatArray) -> None:
    """Write ``exp([v]x)`` (Rodrigues, with the series near ``v = 0``)."""
    t2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2]
    if t2 < 1e-8:
        a = 1.0 - t2 / 6.0 + t2 * t2 / 120.0
        bb = 0.5 - t2 / 24.0 + t2 * t2 / 720.0
    else:
        th = np.sqrt(t2)
        a = np.sin(th) / th
        bb = (1.0 - np.cos(th)) / t2
    S = np.empty((3, 3))
    _skew_into(v, S)
    for p in range(3):
        for q in range(3):
            SS = S[p, 0] * S[0, q] + S[p, 1] * S[1, q] + S[p, 2] * S[2, q]
            out[p, q] = (1.0 if p == q else 0.0) + a * S[p, q] + bb * SS


@jit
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
    else:  # near pi: the axis from the symmetric part
        k = 0
        for q in range(1, 3):
            if R[q, q] > R[k, k]:
                k = q
        bkk = np.sqrt(0.5 * (R[k, k] + 1.0))
        ax = np.empty(3)
        for q in range(3):
            ax[q] = 0.25 * (R[q, k] + R[k, q]) / bkk if q != k else bkk
        sgn = -1.0 if ax[0] * v0 + ax[1] * v1 + ax[2] * v2 < 0.0 else 1.0
        for q in range(3):
            out[q] = sgn * th * ax[q]


@jit
def _dlog_inv_left(phi: FloatArray, out: FloatArray) -> None:
    r"""Write :math:`J_l^{-1}(\phi)`: ``dphi = J_l^-1 dpsi`` when ``dR = [dpsi]x R``."""
    t2 = phi[0] ** 2 + phi[1] ** 2 + phi[2] ** 2
    if t2 < 1e-8:
        g = 1.0 / 12.0 + t2 / 720.0
    else:
        th = np.sqrt(t2)
        g = (1.0 - 0.5 * th * np.sin(th) / (1.0 - np.cos(th))) / t2
    S = np.empty((3, 3))
    _skew_into(phi, S)
    for p in range(3):
        for q in range(3):
            SS = S[p, 0] * S[0, q] + S[p, 1] * S[1, q] + S[p, 2] * S[2, q]
            out[p, q] = (1.0 if p == q else 0.0) - 0.5 * S[p, q] + g * SS


@jit
def _spin(y_end: FloatArray, Yrow: FloatArray, out: FloatArray) -> None:
    r"""Write :math:`\mathrm{unskew}(dC\, C^T)`: the hub-frame rotation increment of ``dC``."""
    W = np.zeros((3, 3))
    for p in range(3):
        for q in range(3):
            for e in range(3):
                W[p, q] += Yrow[3 + 3 * p + e] * y_end[3 + 3 * q + e]
    out[0] = 0.5 * (W[2, 1] - W[1, 2])
    out[1] = 0.5 * (W[0, 2] - W[2, 0])
    out[2] = 0.5 * (W[1, 0] - W[0, 1])


@jit
def _end_rotation(y: FloatArray, out: FloatArray) -> None:
    """Write the rotation ``C`` (3, 3) of a state ``y = (r, C, m)`` (``C`` row-major)."""
    for p in range(3):
        for q in range(3):
            out[p, q] = y[3 + 3 * p + q]


# --------------------------------------------------------------------------- multiple shooting

#: Sensitivity directions per segment: rotation ``theta`` (3), moment ``m`` (3), ``F`` (3).
N_DIR = 9
#: Residual modes of :func:`assemble`: tip moment given (dead loads) or tip pose given.
LOADS, POSE = 0, 1


@jit
def node_column(i: int) -> int:
    """Return the first column of the unknowns ``(r_i, theta_i, m_i)`` of interior node ``i``.

    Columns ``0-2`` are the root moment ``m_0 = M_R``; interior node ``i = 1 .. S - 1``
    follows with 9 columns; in ``POSE`` mode the last three are ``F``.
    """
    return 3 + 9 * (i - 1)


@jit
def _direction_column(j: int, k: int, n: int, mode: int) -> int:
    """Return the column of the unknown that direction ``j`` of segment ``k`` varies, or -1.

    Directions as :func:`integrate_segments`: ``0-2`` the start rotation ``theta_k``
    (none at the clamped root), ``3-5`` the start moment (``m_0 = M_R`` at the root),
    ``6-8`` the force ``F`` (an unknown in ``POSE`` mode only); ``n`` is the number of
    unknowns.
    """
    if j < 3:
        return -1 if k == 0 else node_column(k) + 3 + j
    if j < 6:
        return (j - 3) if k == 0 else node_column(k) + 6 + (j - 3)
    return n - 3 + (j - 6) if mode == POSE else -1


@jit
def _residual_rows(k: int, S: int, mode: int) -> tuple[int, int, int]:
    """Return the first rows of the position, rotation and moment residuals of segment ``k``.

    The end of segment ``k`` feeds the continuity of ``(r, C, m)`` at node ``k + 1``,
    rows ``9 k`` to ``9 k + 8``; the last segment's end feeds the tip condition: ``m_end
    - M`` (``LOADS``) or the pose ``(r_end - r_t, log(C_end C_t^T))`` (``POSE``). -1 for a
    residual the segment does not feed.
    """
    row = 9 * k
    if k < S - 1:
        return row, row + 3, row + 6
    if mode == POSE:
        return row, row + 3, -1
    return -1, -1, row


@jit
def _column_units(S: int, n: int, mode: int, length: float, cm: float) -> FloatArray:
    """Return the unit of each unknown: ``1/cm`` (moments), ``l`` (positions), ``1/(cm l)`` (force).

    Rotations are in rad already (unit 1).
    """
    units = np.ones(n)
    units[0:3] = 1.0 / cm
    for i in range(1, S):
        base = node_column(i)
        units[base : base + 3] = length
        units[base + 6 : base + 9] = 1.0 / cm
    if mode == POSE:
        units[n - 3 : n] = 1.0 / (cm * length)
    return units


@jit
def _row_scales(S: int, n: int, mode: int, length: float, cm: float) -> FloatArray:
    """Return the scale of each residual: ``1/l`` (positions), ``cm`` (moments), 1 (rotations)."""
    scale = np.ones(n)
    for k in range(S - 1):
        scale[9 * k : 9 * k + 3] = 1.0 / length
        scale[9 * k + 6 : 9 * k + 9] = cm
    tip = 9 * (S - 1)
    if mode == POSE:
        scale[tip : tip + 3] = 1.0 / length
    else:
        scale[tip : tip + 3] = cm
    return scale


@jit
def _start_directions(
    C_k: FloatArray, root: bool, moment_dirs: bool, force_dirs: bool
) -> tuple[FloatArray, FloatArray, IntArray]:
    """Return the seeds ``(Y, P, rows)`` of one segment's sensitivities.

    ``Y`` (nd, 15) are the start state's derivatives and ``P`` (3, nd) the force
    directions of the ``nd`` directions selected: the start rotation ``theta_k`` (``dC =
    [e_j]x C_k``; none at the clamped ``root``) and moment ``m_k`` if ``moment_dirs``, the
    force ``F`` if ``force_dirs``; ``rows`` their rows in :func:`integrate_segments`'s
    ``Yend``.
    """
    first = 3 if root else 0
    nd = 0
    if moment_dirs:
        nd += 6 - first
    if force_dirs:
        nd += 3
    Y = np.zeros((nd, N_STATE))
    P = np.zeros((3, nd))
    rows = np.empty(nd, dtype=np.int64)
    E = np.empty((3, 3))
    ev = np.zeros(3)
    d = 0
    if moment_dirs:
        for j in range(first, 6):
            rows[d] = j
            if j < 3:  # dC = [e_j]x C_k
                ev[:] = 0.0
                ev[j] = 1.0
                _skew_into(ev, E)
                for p in range(3):
                    for q in range(3):
                        Y[d, 3 + 3 * p + q] = (
                            E[p, 0] * C_k[0, q] + E[p, 1] * C_k[1, q] + E[p, 2] * C_k[2, q]
                        )
            else:
                Y[d, 12 + j - 3] = 1.0
            d += 1
    if force_dirs:
        for j in range(3):
            rows[d] = 6 + j
            P[j, d] = 1.0
            d += 1
    return Y, P, rows


@jit
def _start_state(r_k: FloatArray, C_k: FloatArray, m_k: FloatArray, y: FloatArray) -> None:
    """Write the state ``y = (r, C, m)`` (15,) of a segment start."""
    for q in range(3):
        y[q] = r_k[q]
        y[12 + q] = m_k[q]
        for p in range(3):
            y[3 + 3 * q + p] = C_k[q, p]


@jit
def integrate_segments(
    nodes: FloatArray,
    comp: FloatArray,
    A: FloatArray,
    b: FloatArray,
    sn: IntArray,
    Rs: FloatArray,
    Cs: FloatArray,
    Ms: FloatArray,
    F: FloatArray,
    moment_dirs: bool,
    force_dirs: bool,
    ys: FloatArray,
    yend: FloatArray,
    Yend: FloatArray,
) -> None:
    """Integrate every segment from its start state ``(Rs[k], Cs[k], Ms[k])``.

    ``comp`` holds the compliances at the stage points of the tableau ``(A, b)``
    (:func:`stage_compliances`); the rest as :func:`integrate`.

    Writes the node states ``ys``, the segment end states ``yend`` (S, 15) and the end
    sensitivities ``Yend`` (S, 9, 15), rows ``0-2`` to the start rotation ``theta_k``
    (``dC = [e_j]x C_k``; none for the clamped root segment), ``3-5`` to the start
    moment ``m_k`` and ``6-8`` to ``F``. ``moment_dirs`` and ``force_dirs`` select the
    groups computed; the other rows of ``Yend`` are left as they were.
    """
    S = sn.shape[0] - 1
    y = np.empty(N_STATE)
    for k in range(S):
        Y, P, rows = _start_directions(Cs[k], k == 0, moment_dirs, force_dirs)
        _start_state(Rs[k], Cs[k], Ms[k], y)
        _integrate(nodes, comp, A, b, sn[k], sn[k + 1], y, F, Y, P, ys)
        yend[k, :] = y
        for d in range(rows.shape[0]):
            Yend[k, rows[d], :] = Y[d, :]


@jit
def _pose_residual(
    y_end: FloatArray,
    C_end: FloatArray,
    r_next: FloatArray,
    C_next: FloatArray,
    r_row: int,
    c_row: int,
    Rv: FloatArray,
    Rm: FloatArray,
    rho: FloatArray,
    Jl: FloatArray,
) -> None:
    r"""Write the position and rotation mismatch of a segment end with the next node.

    ``Rv[r_row:] = r_end - r_next`` and ``Rv[c_row:] = rho = log(C_end C_next^T)``, the
    next node being the next segment's start or the prescribed tip pose. Also writes
    ``Rm = C_end C_next^T`` and :math:`J_l^{-1}(\rho)` into ``Jl``, for the Jacobian.
    """
    Rm[:, :] = C_end @ C_next.T
    _log_so3(Rm, rho)
    _dlog_inv_left(rho, Jl)
    for q in range(3):
        Rv[r_row + q] = y_end[q] - r_next[q]
        Rv[c_row + q] = rho[q]


@jit
def _moment_residual(y_end: FloatArray, m_next: FloatArray, m_row: int, Rv: FloatArray) -> None:
    """Write ``Rv[m_row:] = m_end - m_next``: the next start moment, or the tip moment ``M``."""
    for q in range(3):
        Rv[m_row + q] = y_end[12 + q] - m_next[q]


@jit
def _next_node_columns(
    base: int, r_row: int, c_row: int, m_row: int, Jl: FloatArray, Rm: FloatArray, J: FloatArray
) -> None:
    """Write the continuity rows' derivatives to the next node's unknowns (columns ``base``).

    ``-1`` for its position and moment; ``d rho = J_l^-1 (dpsi_end - Rm dtheta_next)``
    for its rotation.
    """
    JR = Jl @ Rm
    for p in range(3):
        J[r_row + p, base + p] = -1.0
        J[m_row + p, base + 6 + p] = -1.0
        for q in range(3):
            J[c_row + p, base + 3 + q] = -JR[p, q]


@jit
def _start_position_columns(base: int, r_row: int, J: FloatArray) -> None:
    """Add the derivative to the segment's start position (columns ``base``): a rigid shift."""
    for q in range(3):
        J[r_row + q, base + q] += 1.0


@jit
def _sensitivity_columns(
    k: int,
    n: int,
    mode: int,
    r_row: int,
    c_row: int,
    m_row: int,
    y_end: FloatArray,
    Y_end: FloatArray,
    Jl: FloatArray,
    J: FloatArray,
) -> None:
    """Add the derivatives to the segment's own start rotation and moment, and to ``F``.

    From the end sensitivities ``Y_end`` (9, 15): ``dr_end``, the rotation ``J_l^-1
    dpsi_end`` with ``dpsi_end = unskew(dC_end C_end^T)``, and ``dm_end``.
    """
    dpsi = np.empty(3)
    for j in range(N_DIR):
        col = _direction_column(j, k, n, mode)
        if col < 0:
            continue
        if r_row >= 0:
            _spin(y_end, Y_end[j], dpsi)
            for p in range(3):
                J[r_row + p, col] += Y_end[j, p]
                J[c_row + p, col] += Jl[p, 0] * dpsi[0] + Jl[p, 1] * dpsi[1] + Jl[p, 2] * dpsi[2]
        if m_row >= 0:
            for p in range(3):
                J[m_row + p, col] += Y_end[j, 12 + p]


@jit
def _scale_system(scale: FloatArray, units: FloatArray, Rv: FloatArray, J: FloatArray) -> None:
    """Make ``Rv`` and ``J`` unit-free: rows times ``scale``, columns times ``units``."""
    n = Rv.shape[0]
    for p in range(n):
        Rv[p] *= scale[p]
        for q in range(n):
            J[p, q] *= scale[p] * units[q]


@jit
def assemble(
    sn: IntArray,
    Rs: FloatArray,
    Cs: FloatArray,
    Ms: FloatArray,
    yend: FloatArray,
    Yend: FloatArray,
    mode: int,
    M_tip: FloatArray,
    r_t: FloatArray,
    C_t: FloatArray,
    length: float,
    cm: float,
    Rv: FloatArray,
    J: FloatArray,
) -> None:
    """Write the scaled residual ``Rv`` and Jacobian ``J`` of the multiple-shooting system.

    Unknowns (columns): ``m_0``; per interior node ``(r_i, theta_i, m_i)``; ``F`` in
    ``POSE`` mode. Residuals (rows): per interior node the continuity of ``r``, ``C``
    (``log(C_end C_i^T)``) and ``m``; at the tip ``m_end - M`` (``LOADS``) or
    ``(r_end - r_t, log(C_end C_t^T))`` (``POSE``). Rows are made nondimensional by
    ``1/l`` (positions) and ``cm`` (moments), columns by the units ``l`` (positions),
    ``1/cm`` (moments) and ``1/(cm l)`` (force), so ``Rv`` and ``J`` are unit-free.
    """
    S = sn.shape[0] - 1
    n = J.shape[0]
    J[:, :] = 0.0
    C_end = np.empty((3, 3))
    Rm = np.empty((3, 3))
    rho = np.empty(3)
    Jl = np.empty((3, 3))
    for k in range(S):
        last = k == S - 1
        r_row, c_row, m_row = _residual_rows(k, S, mode)
        _end_rotation(yend[k], C_end)
        if r_row >= 0:
            r_next = Rs[k + 1] if not last else r_t
            C_next = Cs[k + 1] if not last else C_t
            _pose_residual(yend[k], C_end, r_next, C_next, r_row, c_row, Rv, Rm, rho, Jl)
        if m_row >= 0:
            _moment_residual(yend[k], Ms[k + 1] if not last else M_tip, m_row, Rv)
        if not last:
            _next_node_columns(node_column(k + 1), r_row, c_row, m_row, Jl, Rm, J)
        if k > 0 and r_row >= 0:
            _start_position_columns(node_column(k), r_row, J)
        _sensitivity_columns(k, n, mode, r_row, c_row, m_row, yend[k], Yend[k], Jl, J)
    _scale_system(_row_scales(S, n, mode, length, cm), _column_units(S, n, mode, length, cm), Rv, J)


@jit
def tip_residual(
    y_end: FloatArray, r_t: FloatArray, C_t: FloatArray, length: float, Rv: FloatArray
) -> float:
    """Write the scaled tip rows of the ``POSE`` residual and return their largest magnitude.

    ``Rv = ((r_end - r_t) / l, log(C_end C_t^T))`` from the end state ``y_end`` (15,) of
    the last segment: the same numbers as the tip rows of :func:`assemble`, without its
    Jacobian (which needs the sensitivities). Non-finite if the state is.
    """
    Ce = np.empty((3, 3))
    _end_rotation(y_end, Ce)
    rho = np.empty(3)
    _log_so3(Ce @ C_t.T, rho)
    scale = 1.0 / length
    res, total = 0.0, 0.0
    for q in range(3):
        Rv[q] = (y_end[q] - r_t[q]) * scale
        Rv[3 + q] = rho[q]
        res = max(res, abs(Rv[q]), abs(rho[q]))
        total += abs(Rv[q]) + abs(rho[q])
    return res if np.isfinite(total) else np.inf


@jit
def _pose_jacobian_inverse(
    K: FloatArray, F_g: FloatArray, r_g: FloatArray, length: float, cm: float, out: FloatArray
) -> None:
    """Write the inverse Jacobian (6, 6) of the one-segment ``POSE`` system from its stiffness.

    At an equilibrium with stiffness ``K``, force ``F_g`` and tip position ``r_g``, along
    the equilibria ``dF = K_F (du, dphi)``, ``dM = K_M (du, dphi)`` and ``dM_R = dM + du x
    F + r_tip x dF``: rows ``(dM_R, dF)`` [N m, N] per ``(du, dphi)`` [m, rad], in the
    scaled units of :func:`assemble`.
    """
    for q in range(6):
        k0, k1, k2 = K[0, q], K[1, q], K[2, q]
        out[0, q] = K[3, q] + r_g[1] * k2 - r_g[2] * k1
        out[1, q] = K[4, q] + r_g[2] * k0 - r_g[0] * k2
        out[2, q] = K[5, q] + r_g[0] * k1 - r_g[1] * k0
        out[3, q], out[4, q], out[5, q] = k0, k1, k2
    # du x F = -[F]x du
    out[0, 1] += F_g[2]
    out[0, 2] -= F_g[1]
    out[1, 0] -= F_g[2]
    out[1, 2] += F_g[0]
    out[2, 0] += F_g[1]
    out[2, 1] -= F_g[0]
    for p in range(6):
        row = cm if p < 3 else cm * length
        for q in range(6):
            out[p, q] *= row * (length if q < 3 else 1.0)


@jit
def neighbour_start(
    K: FloatArray,
    F_g: FloatArray,
    M_g: FloatArray,
    r_g: FloatArray,
    C_g: FloatArray,
    dr: FloatArray,
    C_new: FloatArray,
    length: float,
    cm: float,
    loads: FloatArray,
    jac_inv: FloatArray,
) -> tuple[float, float]:
    r"""Predict the loads at a new pose from a neighbouring solution and its stiffness.

    ``K`` (6, 6), ``F_g, M_g`` and ``r_g`` [N, N m, m] are the neighbour's stiffness, tip
    loads and tip position; ``C_g`` and ``C_new`` (3, 3) its and the new elastic tip
    rotation, ``dr`` [m] the tip displacement change. Writes ``loads = (F_g, M_g) + K
    (dr, phi)``, ``phi = log(C_new C_g^T)``, and the neighbour's inverse Jacobian of the
    one-segment ``POSE`` system (:func:`_pose_jacobian_inverse`) into ``jac_inv`` (6, 6).
    Returns the largest scaled pose change ``delta = max(|dr| / l, |phi|)`` and the
    squared norm of the scaled pose change (the neighbour's residual at the new pose)
    [-].
    """
    e = np.empty(6)
    rho = np.empty(3)
    _log_so3(C_new @ C_g.T, rho)
    delta, norm = 0.0, 0.0
    for q in range(3):
        e[q], e[3 + q] = dr[q], rho[q]
        delta = max(delta, abs(dr[q]) / length, abs(rho[q]))
        norm += (dr[q] / length) ** 2 + rho[q] ** 2
    for p in range(6):
        acc = 0.0
        for q in range(6):
            acc += K[p, q] * e[q]
        loads[p] = (F_g[p] if p < 3 else M_g[p - 3]) + acc
    _pose_jacobian_inverse(K, F_g, r_g, length, cm, jac_inv)
    return delta, norm if np.isfinite(norm) else np.inf


@jit
def stiffness_rows(
    X: FloatArray, Y_last: FloatArray, S: int, length: float, cm: float, K: FloatArray
) -> None:
    """Write the tip stiffness ``K`` (6, 6) from the scaled unknowns' tangent ``X`` (n, 6).

    ``X = dx/d(u_t, phi_t)`` of the ``POSE`` system; ``dF`` is its force part and
    ``dM = dm_end`` follows from the last segment's sensitivities ``Y_last`` (9, 15) to
    its start rotation, start moment and ``F``.
    """
    n = X.shape[0]
    force_unit = 1.0 / (cm * length)
    base = 0 if S == 1 else node_column(S - 1)
    for q in range(6):
        for p in range(3):
            K[p, q] = X[n - 3 + p, q] * force_unit
            dm = 0.0
            for j in range(3):
                dm += Y_last[6 + j, 12 + p] * X[n - 3 + j, q]
            dm *= force_unit
            if S == 1:
                acc = 0.0
                for j in range(3):
                    acc += Y_last[3 + j, 12 + p] * X[j, q]
                dm += acc / cm
            else:
                acc, acm = 0.0, 0.0
                for j in range(3):
                    acc += Y_last[j, 12 + p] * X[base + 3 + j, q]
                    acm += Y_last[3 + j, 12 + p] * X[base + 6 + j, q]
                dm += acc + acm / cm
            K[3 + p, q] = dm


@jit
def apply_step(
    dx: FloatArray,
    S: int,
    mode: int,
    Rs: FloatArray,
    Cs: FloatArray,
    Ms: FloatArray,
    F: FloatArray,
    length: float,
    cm: float,
) -> None:
    """Add the scaled Newton step ``dx`` to the unknowns (rotations multiplicatively)."""
    E = np.empty((3, 3))
    v = np.empty(3)
    for q in range(3):
        Ms[0, q] += dx[q] / cm
    for i in range(1, S):
        base = node_column(i)
        for q in range(3):
            Rs[i, q] += dx[base + q] * length
            v[q] = dx[base + 3 + q]
            Ms[i, q] += dx[base + 6 + q] / cm
        _exp_so3(v, E)
        Cs[i, :, :] = E @ Cs[i]
    if mode == POSE:
        n = dx.shape[0]
        for q in range(3):
            F[q] += dx[n - 3 + q] / (cm * length)


# --------------------------------------------------------------------------- warm pose solve

#: Status codes of the Newton solvers (:mod:`bearingless.flexbeam.shooting` re-exports
#: the first three) and of :func:`warm_pose`, whose ``NOT_WARM`` means that its path does
#: not apply (arguments to be checked, a guess of other built-in angles, a non-finite
#: start, several shooting segments): the caller takes the general path.
CONVERGED, MAX_ITER, DIVERGED, NOT_WARM = 0, 1, 2, 3
#: A rotation matrix ``C`` of the arguments has ``|C^T C - I|`` at most ``ROTATION_TOL``
#: off its diagonal and ``ROTATION_TOL + ROTATION_TOL_DIAGONAL`` on it
#: (``arguments.rotation_matrix``, :func:`_warm_arguments_fit`).
ROTATION_TOL, ROTATION_TOL_DIAGONAL = 1e-9, 1e-5


@jit
def _lu_solve(A: FloatArray, B: FloatArray) -> bool:
    """Overwrite ``B`` (n, m) with ``A^-1 B`` and ``A`` (n, n) with its LU factors.

    Gaussian elimination with partial pivoting (as LAPACK's ``dgesv``, which rounds its
    updates in another order). Returns False for an exactly zero pivot (``A`` singular,
    where ``numpy.linalg`` raises ``LinAlgError``).
    """
    n = A.shape[0]
    m = B.shape[1]
    for k in range(n):
        p = k
        big = abs(A[k, k])
        for i in range(k + 1, n):
            if abs(A[i, k]) > big:
                big = abs(A[i, k])
                p = i
        if big == 0.0:
            return False
        if p != k:
            for j in range(n):
                A[k, j], A[p, j] = A[p, j], A[k, j]
            for j in range(m):
                B[k, j], B[p, j] = B[p, j], B[k, j]
        inv = 1.0 / A[k, k]
        for i in range(k + 1, n):
            f = A[i, k] * inv
            A[i, k] = f
            for j in range(k + 1, n):
                A[i, j] -= f * A[k, j]
            for j in range(m):
                B[i, j] -= f * B[k, j]
    for k in range(n - 1, -1, -1):
        for j in range(m):
            acc = B[k, j]
            for q in range(k + 1, n):
                acc -= A[k, q] * B[q, j]
            B[k, j] = acc / A[k, k]
    return True


@jit
def _warm_arguments_fit(u: FloatArray, C: FloatArray, C_root_g: FloatArray, C0: FloatArray) -> bool:
    """Return whether ``u`` is finite, ``C`` a rotation and the guess's root this beam's.

    The checks of ``solve_tip_pose``'s arguments (:data:`ROTATION_TOL`, as
    ``arguments.rotation_matrix``) and of its ``rotated`` guess; where one fails the
    general path raises its message or turns the guess.
    """
    for q in range(3):
        if not np.isfinite(u[q]):
            return False
        for p in range(3):
            if C_root_g[p, q] != C0[p, q]:
                return False
            d = C[0, p] * C[0, q] + C[1, p] * C[1, q] + C[2, p] * C[2, q]
            if p == q:
                if not abs(d - 1.0) <= ROTATION_TOL + ROTATION_TOL_DIAGONAL:
                    return False
            elif not abs(d) <= ROTATION_TOL:
                return False
    return True


@jit
def warm_pose(
    nodes: FloatArray,
    comp: FloatArray,
    A: FloatArray,
    b: FloatArray,
    C0: FloatArray,
    tip0: FloatArray,
    ea_nodes: FloatArray,
    sn: IntArray,
    length: float,
    cm: float,
    ei_bending: float,
    kl_per_segment: float,
    K_g: FloatArray,
    F_g: FloatArray,
    M_g: FloatArray,
    r_g: FloatArray,
    C_g: FloatArray,
    u_g: FloatArray,
    C_root_g: FloatArray,
    residual_g: float,
    u: FloatArray,
    C: FloatArray,
    tol: float,
    max_iter: int,
    predictor_error: float,
    contraction: float,
    ys: FloatArray,
    out: FloatArray,
) -> tuple[int, int, float, float, int, int]:
    r"""Solve a one-segment pose from a neighbour with its stiffness: the whole warm solve.

    The compiled form of ``warm_start.from_neighbour`` with ``Shooting.chord``,
    ``Shooting.stiffness`` and the data of ``Shooting.solution``: the start
    :func:`neighbour_start` (``K_g, F_g, M_g`` the neighbour's stiffness and tip loads,
    ``r_g`` its tip position, ``C_g`` its elastic tip rotation, ``u_g`` its tip
    displacement, ``C_root_g`` its root rotation, ``residual_g`` its residual), then
    chord steps with its inverse Jacobian integrating the state alone until the
    residual is predicted (linear contraction at the slowest rate seen) to meet ``tol``,
    from there (or after a step that reduces the residual by less than
    ``contraction``) Newton steps with the exact Jacobian; the converged state
    integrated with its sensitivities gives the exact tip stiffness by the implicit
    function theorem. Grid arguments as :func:`integrate_segments` (``C0, tip0``: the
    root rotation and undeformed tip, ``ea_nodes``: ``EA`` at the nodes, ``sn`` the
    nodes ``(0, n)`` of the one segment, ``ei_bending``: the smallest bending stiffness,
    for the segment count with ``kl_per_segment``); the pose sought ``u`` [m], ``C``
    [-].

    Writes the node states ``ys`` (n + 1, 15) and ``out`` (66,): ``F, M`` (tip loads
    [N, N m]), ``u, C`` (tip pose reached, ``C`` row-major), ``-F, -M_R`` (root loads),
    ``K`` (6, 6, row-major), and the predicted start loads. Returns ``(status,
    iterations, residual, smallest stretch 1 + N/EA, integrations with sensitivities,
    integrations of the state alone)``; ``status`` is :data:`CONVERGED`,
    :data:`MAX_ITER`, :data:`DIVERGED` (the chord failed: the caller runs Newton) or
    :data:`NOT_WARM`.

    Notes
    -----
    The start :math:`(F, M) = (F_g, M_g) + K_g\,(u - u_g,\ \log(C C_g^T))` at the target
    tip, the chord and Newton steps and the stiffness
    :math:`J\,dx = -\partial R/\partial(u_t, \phi_t)` are those of the Python path
    (``docs/theory.md`` §4.2, "Newton, continuation, cold poses"; §4.5); the 6x6 solves
    by :func:`_lu_solve` and the products by loops round differently from LAPACK and
    BLAS (the results agree to round-off).
    """
    nn = nodes.shape[0]
    if not _warm_arguments_fit(u, C, C_root_g, C0):
        return NOT_WARM, 0, np.inf, 0.0, 0, 0
    dr = np.empty(3)
    for q in range(3):
        dr[q] = u[q] - u_g[q]
    loads = out[60:66]
    jac_inv = np.empty((6, 6))
    delta, norm0 = neighbour_start(K_g, F_g, M_g, r_g, C_g, dr, C, length, cm, loads, jac_inv)
    finite = True
    for q in range(6):
        finite = finite and np.isfinite(loads[q])
    if not (norm0 < np.inf and finite):
        return NOT_WARM, 0, np.inf, 0.0, 0, 0
    # one shooting segment (shooting.segment_nodes)
    force = np.sqrt(loads[0] * loads[0] + loads[1] * loads[1] + loads[2] * loads[2])
    x = min(length * np.sqrt(abs(force) / ei_bending) / kl_per_segment, nn - 1)
    if np.ceil(x) > 1.0:
        return NOT_WARM, 0, np.inf, 0.0, 0, 0
    # the segment count and mode as run-time integers: the callees' compiled versions
    # for the Python path serve (literal constants would compile new ones)
    S = sn.shape[0] - 1
    mode = POSE + 0 * S
    # the target tip and the start (Shooting.start at the target tip)
    r_t = np.empty(3)
    C_t = np.empty((3, 3))
    for p in range(3):
        r_t[p] = tip0[p] + u[p]
        for q in range(3):
            C_t[p, q] = C[p, 0] * C0[0, q] + C[p, 1] * C0[1, q] + C[p, 2] * C0[2, q]
    F = np.empty(3)
    Rs = np.zeros((1, 3))
    Cs = np.empty((1, 3, 3))
    Ms = np.empty((1, 3))
    Cs[0] = C0
    F[:] = loads[0:3]
    Ms[0, 0] = loads[3] + (r_t[1] * F[2] - r_t[2] * F[1])
    Ms[0, 1] = loads[4] + (r_t[2] * F[0] - r_t[0] * F[2])
    Ms[0, 2] = loads[5] + (r_t[0] * F[1] - r_t[1] * F[0])
    yend = np.empty((1, N_STATE))
    Yend = np.zeros((1, N_DIR, N_STATE))
    R = np.empty(6)
    Rj = np.empty(6)
    J = np.empty((6, 6))
    dx = np.empty(6)
    # Shooting.chord, each integration, system and solve at one call site (the compiled
    # size: every call site of a kernel is a copy of it to optimize)
    full = predictor_error * delta * delta + residual_g <= tol
    iters, res_old, norm_old, rate = 0, np.inf, norm0, 0.0
    res, norm = np.inf, np.inf
    n_full, n_state = 0, 0
    sens = full  # the next integration with the sensitivities
    again = False  # the last state integrated again, with its sensitivities
    X = np.empty((6, 6))
    M_at = np.zeros(3)
    r_at = r_t.copy()
    C_at = C_t.copy()
    stiff = False  # converged: the system about the tip reached, for K
    while True:
        integrate_segments(nodes, comp, A, b, sn, Rs, Cs, Ms, F, sens, sens, ys, yend, Yend)
        if sens:
            n_full += 1
        else:
            n_state += 1
        if not again:
            res = tip_residual(yend[0], r_t, C_t, length, R)
            if res <= tol:
                if not sens:
                    sens = again = True  # the same state again, with its sensitivities for K
                    continue
                stiff = True
            else:
                norm = np.inf
                if res < np.inf:
                    norm = 0.0
                    for q in range(6):
                        norm += R[q] * R[q]
                if iters >= max_iter:
                    return MAX_ITER, iters, res, 0.0, n_full, n_state
                if not norm < norm_old:
                    return DIVERGED, iters, res, 0.0, n_full, n_state
                if not (full or res < contraction * res_old):
                    # the chord stalls: Newton from here, with this state's Jacobian
                    full = sens = again = True
                    continue
        elif res <= tol:
            stiff = True
        if not stiff:
            again = False
            iters += 1
        if stiff or full:
            X[:, :] = 0.0
            if stiff:  # Shooting.stiffness: the POSE system about the tip pose reached
                for q in range(3):
                    M_at[q], r_at[q] = yend[0, 12 + q], yend[0, q]
                    X[q, q] = 1.0 / length
                    X[3 + q, 3 + q] = 1.0
                _end_rotation(yend[0], C_at)
            else:
                for q in range(6):
                    X[q, q] = 1.0
            assemble(sn, Rs, Cs, Ms, yend, Yend, mode, M_at, r_at, C_at, length, cm, Rj, J)
            if not _lu_solve(J, X):
                return DIVERGED, iters, res, 0.0, n_full, n_state
            if stiff:
                break
            jac_inv[:, :] = X
        # the contraction is linear but uneven: predict with the slowest seen so far
        seen = res / res_old if res_old < np.inf else res / max(delta, res)
        if seen > rate:
            rate = seen
        full = full or rate * res <= tol
        sens = full
        res_old, norm_old = res, norm
        for p in range(6):
            acc = 0.0
            for q in range(6):
                acc += jac_inv[p, q] * R[q]
            dx[p] = -acc
        apply_step(dx, S, mode, Rs, Cs, Ms, F, length, cm)
    tip, C_end = yend[0], C_at
    K = np.empty((6, 6))
    stiffness_rows(X, Yend[0], S, length, cm, K)
    # Shooting.solution: its fields, and the smallest stretch 1 + (C e1 . F) / EA
    stretch = np.inf
    for i in range(nn):
        s = 1.0 + (ys[i, 3] * F[0] + ys[i, 6] * F[1] + ys[i, 9] * F[2]) / ea_nodes[i]
        if s < stretch or s != s:  # a NaN stays
            stretch = s
    for q in range(3):
        out[q] = F[q]
        out[3 + q] = tip[12 + q]
        out[6 + q] = tip[q] - tip0[q]
        out[18 + q] = -F[q]
        out[21 + q] = -Ms[0, q]
        for p in range(3):
            out[9 + 3 * q + p] = (
                C_end[q, 0] * C0[p, 0] + C_end[q, 1] * C0[p, 1] + C_end[q, 2] * C0[p, 2]
            )
    for p in range(6):
        for q in range(6):
            out[24 + 6 * p + q] = K[p, q]
    return CONVERGED, iters, res, stretch, n_full, n_state
