r"""Hill's method: Floquet exponents of a periodic second-order system by harmonic balance.

Private to :mod:`bearingless.linear.floquet`, which re-exports the public names
(``docs/theory.md`` §14, "Hill's method"). The system
``M(psi) q'' + C(psi) q' + K(psi) q = 0``, periodic in the azimuth ``psi = Omega t``,
is sampled at 64 azimuths and the solution expanded as
``x(t) = e^{st} sum_{m=-H..H} x_m e^{i m Omega t}``, in the equivalent real basis
``1, cos m psi, sin m psi`` so that the eigenproblem is real (:func:`floquet_hill`,
Notes; Peters & Hohenemser 1971 and Bauchau & Nikishkov 2001 relate it to the
transition matrix of :mod:`bearingless.linear.floquet`).

Each Floquet exponent appears as a family ``s + i k Omega``; the representative is the
member whose weighted eigenvector peaks in ``x_0`` (the frequency ambiguity resolved by
eigenvector content, as for the transition matrix), a near-tie between two harmonics
resolved by the harmonic-shift correlation of the eigenvectors
(:func:`_hill_representatives`) and any surplus member dropped by its share in ``x_0``
(:func:`_drop_surplus`). ``H`` grows by 2 until the exponents settle; from the second
truncation on, the representatives of the one before are refined by inverse iteration
(:func:`_refined_representatives`) and the whole eigenproblem is solved only when that
cannot vouch for the same selection.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from ..errors import ConvergenceError
from .eigen import Modes, finite_eigenpairs, modes_from_eigenvectors

__all__ = ["HillResult", "floquet_hill"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


@dataclass(frozen=True, slots=True, eq=False)
class HillResult:
    """Floquet exponents of a periodic second-order system by Hill's method."""

    exponents: ComplexArray  #: s_j = -sigma_j + i omega_j [1/s], aligned with ``modes``
    modes: Modes  #: labelled modes (dominant harmonic is the zeroth)
    harmonics: int  #: truncation H: harmonics -H..H of the solution [-]
    change: float  #: max |s(H) - s(H - 2)| / max |s| at acceptance [-]

    def to_dict(self) -> dict[str, Any]:
        """Return the JSON-ready summary.

        Returns
        -------
        dict
            ``{"method": "hill", "harmonics", "change", "modes"}``.
        """
        return {
            "method": "hill",
            "harmonics": self.harmonics,
            "change": self.change,
            "modes": self.modes.to_dict()["modes"],
        }


_HILL_SAMPLES = 64  # azimuth quadrature: exact for trigonometric polynomials of degree < 32


class _Galerkin:
    """The Galerkin products of the sampled coefficients with the real basis, grown with H.

    ``samples`` has shape ``(n_q, 3, n, n)``: ``(M, C, K)`` at ``n_q`` equally spaced
    azimuths. :meth:`products` returns ``G[x, a, i, b, j] = mean(phi_a X_ij phi_b) /
    mean(phi_a^2)`` for the basis ``1, cos m psi, sin m psi``, ``m = step..H``; a larger
    ``H`` adds only the rows and columns of its new basis functions (each entry is the
    same sum over the azimuths whatever the size: the matrices of each truncation are
    those of computing them whole). The products are exact while the degree of the
    coefficients plus ``2 H`` stays below ``n_q``. ``step``: only the harmonics ``m``
    that are multiples of ``step`` (:func:`_period_step`).
    """

    def __init__(self, samples: FloatArray, step: int) -> None:
        n_q = samples.shape[0]
        self.samples = samples
        self.step = step
        self.psi = 2.0 * np.pi * np.arange(n_q) / n_q
        self.Phi = np.ones((1, n_q))
        self.G = self._block(self.Phi, self.Phi) / 1.0  # mean(1^2) = 1

    def _block(self, rows: FloatArray, cols: FloatArray) -> FloatArray:
        out: FloatArray = np.einsum("aq,qxij,bq->xaibj", rows, self.samples, cols)
        out /= self.samples.shape[0]
        return out

    def products(self, H: int) -> FloatArray:
        """Return ``G`` for the truncation ``H``, shape ``(3, nb, n, nb, n)``."""
        orders = range(self.step, H + 1, self.step)
        nb = 2 * len(orders) + 1
        old = self.Phi.shape[0]
        if nb > old:
            new = []
            for m in orders[(old - 1) // 2 :]:
                new += [np.cos(m * self.psi), np.sin(m * self.psi)]
            Phi_new = np.array(new)
            Phi = np.vstack([self.Phi, Phi_new])
            n = self.samples.shape[2]
            G = np.empty((3, nb, n, nb, n))
            G[:, :old, :, :old] = self.G
            G[:, old:] = self._block(Phi_new, Phi) / 0.5  # mean(cos^2) = mean(sin^2)
            G[:, :old, :, old:] = self._block(self.Phi, Phi_new)
            G[:, 1:old, :, old:] /= 0.5
            self.Phi, self.G = Phi, G
        return self.G[:, :nb, :, :nb]


def _hill_pencil(
    galerkin: _Galerkin, Omega: float, H: int
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Return the real Hill matrices for the basis ``1, cos m psi, sin m psi``, ``m = step..H``.

    From the Galerkin products of ``galerkin`` (:class:`_Galerkin`) and the derivative
    of the basis.
    """
    G = galerkin.products(H)
    _, nb, n, _, _ = G.shape
    size = nb * n
    Mh, Ch, Kh = (G[x].reshape(size, size) for x in range(3))
    D = np.zeros((nb, nb))
    for i, m in enumerate(range(galerkin.step, H + 1, galerkin.step), start=1):
        c, s_ = 2 * i - 1, 2 * i
        D[c, s_] = m * Omega  # (a cos + b sin)' = m Omega (b cos - a sin)
        D[s_, c] = -m * Omega
    Dn = np.kron(D, np.eye(n))
    return Mh, 2.0 * Mh @ Dn + Ch, Mh @ Dn @ Dn + Ch @ Dn + Kh


#: Harmonic content of the coefficients, relative to the largest, below which a
#: harmonic counts as absent (round-off of the samples: measured 1e-16 for the odd
#: harmonics of a four-bladed rotor in multiblade coordinates) [-].
_ABSENT = 1e-12


def _period_step(samples: FloatArray) -> int:
    """Return the largest power of 2, ``s``, whose multiples hold every harmonic present.

    The coefficients' period is then ``2 pi / s`` (``s`` divides the samples). The Hill
    matrix of such a system couples harmonic ``m`` of the solution only with
    ``m + k s``: it splits into ``s`` blocks, and the representatives (eigenvectors
    peaking in harmonic 0) are those of the block of the multiples of ``s``.
    """
    n_q = samples.shape[0]
    content = np.abs(np.fft.rfft(samples.reshape(n_q, -1), axis=0)).max(axis=1)
    top = float(content.max())
    if top == 0.0:
        return 1
    present = np.flatnonzero(content > _ABSENT * top)
    step = 1
    while n_q % (2 * step) == 0 and 2 * step < n_q and np.all(present % (2 * step) == 0):
        step *= 2
    return step


@dataclass(frozen=True, slots=True)
class _Representatives:
    """The representatives of one truncation: exponents, harmonic-0 parts, shares."""

    s: ComplexArray  #: exponents [1/s]
    v: ComplexArray  #: harmonic-0 parts of the eigenvectors (n, k)
    share: FloatArray  #: weighted content in harmonic 0 [-]
    #: displacement parts of the eigenvectors in the real basis of :func:`_hill_pencil`
    #: (nb n, k): the starts of :func:`_refined_representatives` at the next truncation
    vectors: ComplexArray

    def subset(self, keep: Any) -> _Representatives:
        """Return the representatives ``keep`` (index or mask)."""
        return _Representatives(
            self.s[keep], self.v[:, keep], self.share[keep], self.vectors[:, keep]
        )


def _harmonics(R: ComplexArray, H: int, n: int, step: int) -> ComplexArray:
    """Return the complex harmonics ``-H..H`` (2H + 1, n, k) of real-basis vectors ``R``.

    ``a cos + b sin = (a - i b)/2 e^{i m psi} + (a + i b)/2 e^{-i m psi}``.
    """
    R3 = R.reshape(R.shape[0] // n, n, -1)
    X = np.zeros((2 * H + 1, *R3.shape[1:]), dtype=complex)
    X[H] = R3[0]
    for i, m in enumerate(range(step, H + 1, step), start=1):
        a_m, b_m = R3[2 * i - 1], R3[2 * i]
        X[H + m] = 0.5 * (a_m - 1j * b_m)
        X[H - m] = 0.5 * (a_m + 1j * b_m)
    return X


def _hill_representatives(
    pencil: tuple[FloatArray, FloatArray, FloatArray],
    Omega: float,
    H: int,
    weights: FloatArray,
    mixed: bool = False,
    step: int = 1,
) -> _Representatives:
    """Return the exponents whose eigenvector peaks in harmonic 0, and those vectors.

    All eigenpairs of the Hill matrices ``pencil`` (:func:`_hill_pencil`). ``mixed``:
    the system has first-order coordinates (a singular ``M``); the pencil is then
    solved by QZ and its infinite eigenvalues dropped. ``step``: the coefficients'
    period is ``2 pi / step`` (:func:`_period_step`); the block of the harmonics that
    are multiples of ``step`` is solved, the other harmonics of ``-H..H`` are zero.
    """
    M2, M1, M0 = pencil
    size = M2.shape[0]
    n = weights.size
    if mixed:
        A = np.block([[np.zeros((size, size)), np.eye(size)], [-M0, -M1]])
        lam, vec = finite_eigenpairs(A, scipy.linalg.block_diag(np.eye(size), M2))
    else:
        A = np.block(
            [
                [np.zeros((size, size)), np.eye(size)],
                [-np.linalg.solve(M2, M0), -np.linalg.solve(M2, M1)],
            ]
        )
        lam, vec = np.linalg.eig(A)
    R = vec[:size]
    X = _harmonics(R, H, n, step)
    energy = np.einsum("i,mij->mj", weights, np.abs(X) ** 2)
    center = energy[H] / np.maximum(energy.sum(axis=0), np.finfo(float).tiny)
    scale = max(float(np.max(np.abs(lam))), Omega)
    # peaking in harmonic 0, ties included: a mode locked onto a negative real multiplier
    # (Im s = Omega/2) has a real solution, its content split evenly between two harmonics
    peak = energy[H] >= (1.0 - 1e-9) * energy.max(axis=0)
    cand = [j for j in np.argsort(-center) if peak[j] and lam[j].imag > -1e-9 * scale]
    # A mode split almost evenly between two harmonics can peak at harmonic 0 in two
    # members of its family s + i k Omega; keep the one with the larger share. Members
    # of one family have harmonic-shifted eigenvectors; distinct modes whose exponents
    # differ by k Omega (a rotor's multiblade modes in vacuum) do not.
    keep: list[int] = []
    for j in cand:
        duplicate = False
        for i in keep:
            k = (lam[j].imag - lam[i].imag) / Omega
            kk = round(k)
            if kk == 0 or abs(k - kk) > 1e-6 or abs(lam[j].real - lam[i].real) > 1e-7 * scale:
                continue
            if abs(kk) > 2 * H:
                continue
            lo, hi = max(kk, 0), 2 * H + 1 + min(kk, 0)
            u = X[lo:hi, :, i].ravel()
            w = X[lo - kk : hi - kk, :, j].ravel()
            norm = float(np.linalg.norm(u) * np.linalg.norm(w))
            corr = float(abs(np.vdot(u, w))) / max(norm, 1e-300)
            if corr > 0.9:
                duplicate = True
                break
        if not duplicate:
            keep.append(int(j))
    idx = np.array(keep, dtype=np.intp)
    s = lam[idx]
    order = idx[np.lexsort((-s.real, s.imag))]
    return _Representatives(lam[order], X[H][:, order], center[order], R[:, order])


#: Largest share of harmonic 0 a representative found by inverse iteration may leave to
#: the other harmonics: above 1/2 no other member of its family (harmonic-shifted
#: eigenvector) peaks in harmonic 0, so the full eigen-solution would pick it too [-].
_REFINED_SHARE = 0.5
#: Backward error accepted for an eigenpair from inverse iteration,
#: ``|Q(s) x| / ((|s|^2 |M2| + |s| |M1| + |M0|) |x|)`` (round-off: measured 1e-16) [-].
_REFINED_BACKWARD = 1e-12


_REAL_LU = scipy.linalg.get_lapack_funcs(("getrf", "getrs"), dtype=np.float64)
_COMPLEX_LU = scipy.linalg.get_lapack_funcs(("getrf", "getrs"), dtype=np.complex128)


def _refined_representatives(
    pencil: tuple[FloatArray, FloatArray, FloatArray],
    Omega: float,
    H: int,
    weights: FloatArray,
    step: int,
    previous: _Representatives,
) -> _Representatives | None:
    r"""Return the representatives at ``H`` by inverse iteration from those at ``H - 2``.

    Each previous representative ``s_j`` is the shift of an inverse iteration on the
    companion form of Hill's quadratic eigenproblem
    :math:`Q(s)x = (s^2 M_2 + s M_1 + M_0)x = 0`, started from its eigenvector (zero in
    the new harmonics): with :math:`z = (x, y)`, :math:`(A - \sigma)^{-1} z` is
    :math:`w_1 = -Q(\sigma)^{-1}(M_2 y + (M_1 + \sigma M_2)x)`,
    :math:`w_2 = x + \sigma w_1`, one LU of ``Q`` per shift (real for a real shift). It
    converges to the eigenvalue of the truncation ``H`` nearest the shift, the exponent
    as the full eigen-solution gives it to round-off. Returns ``None`` (the caller
    solves the whole eigenproblem) unless every pair converges to a backward error
    below :data:`_REFINED_BACKWARD`, the pairs are distinct, none has a negative
    frequency and each has more than :data:`_REFINED_SHARE` of its weighted content in
    harmonic 0: then each is the one member of its family that peaks there, and the
    set is the full solution's when it is complete (the caller's count).
    """
    M2, M1, M0 = pencil
    size = M2.shape[0]
    n = weights.size
    R_prev = previous.vectors
    starts = np.zeros((size, R_prev.shape[1]), dtype=complex)
    starts[: R_prev.shape[0]] = R_prev
    norms = np.array([np.linalg.norm(M2), np.linalg.norm(M1), np.linalg.norm(M0)])
    # M1 x + M2 (y + sigma x), and (M2 x, M1 x, M0 x); complex copies for complex
    # shifts (a real matrix times a complex vector would be cast on every product)
    real_rates, real_stacked = np.hstack([M1, M2]), np.vstack([M2, M1, M0])
    complex_rates, complex_stacked = real_rates.astype(complex), real_stacked.astype(complex)
    lam = np.empty(previous.s.size, dtype=complex)
    R = np.empty((size, previous.s.size), dtype=complex)
    for j, shift in enumerate(previous.s):
        real = shift.imag == 0.0
        sigma: complex | float = shift.real if real else complex(shift)
        getrf, getrs = _REAL_LU if real else _COMPLEX_LU
        rates, stacked = (real_rates, real_stacked) if real else (complex_rates, complex_stacked)
        lu, piv, info = getrf((sigma * sigma) * M2 + sigma * M1 + M0, overwrite_a=True)
        if info != 0:
            return None
        z = np.zeros(2 * size, dtype=float if real else complex)
        z[:size] = starts[:, j].real if real else starts[:, j]
        z[size:] = sigma * z[:size]
        estimate = complex(sigma)
        for _ in range(30):
            u = z.copy()
            u[size:] += sigma * z[:size]
            w1, info = getrs(lu, piv, rates @ u)
            w = np.concatenate([-w1, z[:size] - sigma * w1])
            nu = np.vdot(z, w) / np.vdot(z, z).real
            if info != 0 or nu == 0.0 or not np.isfinite(nu):
                return None
            new = sigma + 1.0 / complex(nu)
            z = w / np.linalg.norm(w)
            done = abs(new - estimate) <= 1e-15 * max(abs(new), Omega)
            estimate = new
            if done:
                break
        else:
            return None
        x = z[:size]
        parts = (stacked @ x).reshape(3, size)
        residual = (estimate * estimate) * parts[0] + estimate * parts[1] + parts[2]
        bound = float(norms @ [abs(estimate) ** 2, abs(estimate), 1.0]) * np.linalg.norm(x)
        if float(np.linalg.norm(residual)) > _REFINED_BACKWARD * bound:
            return None
        lam[j] = estimate
        R[:, j] = x
    X = _harmonics(R, H, n, step)
    energy = np.einsum("i,mij->mj", weights, np.abs(X) ** 2)
    center = energy[H] / np.maximum(energy.sum(axis=0), np.finfo(float).tiny)
    scale = max(float(np.max(np.abs(lam))), Omega)
    apart = np.abs(lam[:, None] - lam[None, :]) + np.eye(lam.size) * scale
    if np.any(center <= _REFINED_SHARE) or np.any(lam.imag < 0.0) or np.any(apart <= 1e-8 * scale):
        return None
    order = np.lexsort((-lam.real, lam.imag))
    return _Representatives(lam[order], X[H][:, order], center[order], R[:, order])


def _drop_surplus(
    s: ComplexArray, share: FloatArray, Omega: float, n_exp: int
) -> NDArray[np.bool_]:
    """Return which representatives to keep, family members beyond ``n_exp`` dropped.

    The least centred first.

    When the shift correlation cannot tell two members of one family apart (a mode
    split evenly between two harmonics, or eigenvectors blurred by round-off in stiff
    modes), more representatives than exponents survive; the surplus members are
    those of a family (equal real part, frequency equal modulo ``Omega``) with the
    smaller share in harmonic 0.
    """
    keep = np.ones(s.size, dtype=bool)
    scale = max(float(np.max(np.abs(s))) if s.size else 1.0, Omega)

    def surplus() -> int:
        n_real = _real_multipliers(s[keep], Omega, scale)
        return 2 * int(keep.sum()) - n_real - n_exp

    for j in np.argsort(share):
        if surplus() <= 0:
            break
        k = (s.imag - s[j].imag) / Omega
        same = keep & (np.abs(k - np.rint(k)) < 1e-6) & (np.rint(k) != 0)
        same &= np.abs(s.real - s[j].real) < 1e-7 * scale
        if np.any(same & (share >= share[j])):
            keep[j] = False
    return keep


def _exponent_count(s: ComplexArray, Omega: float) -> int:
    """Return how many exponents representatives ``s`` stand for (a complex one: a pair)."""
    scale = float(np.max(np.abs(s))) if s.size else 1.0
    return 2 * s.size - _real_multipliers(s, Omega, scale)


def _real_multipliers(s: ComplexArray, Omega: float, scale: float) -> int:
    """Return how many exponents have a real multiplier: Im s = 0 or Omega/2 (locked).

    Each stands for one exponent, a complex one for a conjugate pair.
    """
    return int(
        np.sum((np.abs(s.imag) < 1e-9 * scale) | (np.abs(s.imag - 0.5 * Omega) < 1e-9 * scale))
    )


def floquet_hill(
    system: Callable[[float], tuple[ArrayLike, ArrayLike, ArrayLike]],
    Omega: float,
    dof_names: Sequence[str],
    *,
    weights: ArrayLike,
    labels: Mapping[str, str] | None = None,
    harmonics: int = 1,
    max_harmonics: int = 15,
    rtol: float = 1e-8,
    first_order: Sequence[str] = (),
) -> HillResult:
    r"""Return the Floquet exponents of a periodic system by Hill's (harmonic balance) method.

    Parameters
    ----------
    system
        ``psi -> (M, C, K)``, periodic in the azimuth ``psi = Omega t`` [rad], a
        trigonometric polynomial of low degree (sampled at 64 azimuths).
    Omega
        Rotor speed [rad/s]; the period is ``2 pi / Omega``.
    dof_names
        Names of the ``n`` coordinates.
    weights
        Participation weights of the coordinates, positive (n,).
    labels
        Physical label of each coordinate name.
    harmonics
        First truncation ``H`` of the solution's harmonics ``-H..H`` [-].
    max_harmonics
        Largest truncation tried [-].
    rtol
        Accepted change of the exponents, relative to the largest, when ``H`` grows by 2.
    first_order
        Names of first-order coordinates (inflow states: zero rows and columns of
        ``M``); their rate terms may vanish too (quasi-static inflow).

    Returns
    -------
    HillResult
        Exponents and modes; the frequency of each is that of its dominant harmonic.

    Raises
    ------
    ConvergenceError
        If the exponents do not settle to ``rtol`` by ``max_harmonics`` or their number
        changes with ``H``.

    Notes
    -----
    With :math:`x(t) = e^{st}\sum_{m=-H}^{H} x_m e^{i m \Omega t}` (computed in the
    equivalent real basis :math:`1, \cos m\psi, \sin m\psi`, so that the eigenproblem
    is real) the periodic system becomes the quadratic eigenproblem of Hill's method
    (Peters & Hohenemser 1971 and Bauchau & Nikishkov 2001 relate it to the transition
    matrix)

    .. math:: \sum_m \bigl[M_{n-m}(s + i m\Omega)^2 + C_{n-m}(s + i m\Omega) + K_{n-m}\bigr]
              x_m = 0, \qquad n = -H..H.

    Each Floquet exponent appears as a family :math:`s + i k\Omega`; the representative
    is the member whose eigenvector has most of its weighted content in ``x_0``: the
    frequency ambiguity of Floquet theory is resolved by eigenvector content, as in
    :func:`floquet_first_order`. For weakly periodic systems (a rotor with one blade
    different, in multiblade coordinates) few harmonics suffice and the stiff modes
    cost nothing extra, unlike time integration of the transition matrix.
    """
    psis = 2.0 * np.pi * np.arange(_HILL_SAMPLES) / _HILL_SAMPLES
    samples = np.array([np.stack([np.asarray(x, float) for x in system(p)]) for p in psis])
    w = np.asarray(weights, dtype=np.float64)
    n = samples.shape[2]
    names = list(dof_names)
    f = np.array([names.index(name) for name in first_order], dtype=np.intp)
    mixed = f.size > 0
    # Exponents: two per second-order coordinate, one per first-order one with a rate.
    C_ff = samples[:, 1][:, f][:, :, f].mean(axis=0)
    n_exp = 2 * (n - f.size) + (int(np.linalg.matrix_rank(C_ff)) if mixed else 0)
    H = int(harmonics)
    step = _period_step(samples)
    galerkin = _Galerkin(samples, step)
    previous = _hill_representatives(_hill_pencil(galerkin, Omega, H), Omega, H, w, mixed, step)
    s_prev = previous.s
    while True:
        H += 2
        pencil = _hill_pencil(galerkin, Omega, H)
        reps = None
        if not mixed and previous.s.size and _exponent_count(previous.s, Omega) == n_exp:
            # the previous truncation's representatives, refined (the full solution if
            # any check fails): one LU per exponent instead of the whole eigenproblem;
            # not with first-order coordinates: their QZ leaves 2.5e-10 of max |s| in
            # the exponents (docs/theory.md 16.7), which refining would change by 1e-9
            reps = _refined_representatives(pencil, Omega, H, w, step, previous)
        if reps is None:
            reps = _hill_representatives(pencil, Omega, H, w, mixed, step)
        reps = reps.subset(_drop_surplus(reps.s, reps.share, Omega, n_exp))
        s, v = reps.s, reps.v
        scale = float(np.max(np.abs(s))) if s.size else 1.0
        complete = _exponent_count(s, Omega) == n_exp
        # Each exponent against the nearest of the previous truncation, up to the
        # family shift i k Omega: for a mode spread evenly over harmonics (one blade
        # moving alone) the centred member may change with H; its exponent does not.
        if s.size and s_prev.size:
            d = s[:, None] - s_prev[None, :]
            d_imag = np.abs(np.mod(d.imag + 0.5 * Omega, Omega) - 0.5 * Omega)
            change = float(np.max(np.min(np.hypot(d.real, d_imag), axis=1)) / scale)
        else:
            change = np.inf
        if complete and change < rtol:
            break
        if max_harmonics <= H:
            raise ConvergenceError(
                f"Hill's method: exponents changed by {change:.1e} (> {rtol:.0e}) from "
                f"H = {H - 2} to {H} harmonics, {s.size} representatives for {n} coordinates"
            )
        s_prev, previous = s, reps
    modes = modes_from_eigenvectors(
        s, v, dof_names=dof_names, weights=w, labels=labels, rotor_speed=Omega
    )
    return HillResult(exponents=modes.eigenvalues, modes=modes, harmonics=H, change=change)
