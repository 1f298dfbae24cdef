r"""The records of an eigen-analysis: :class:`Mode`, :class:`Modes` and how they are built.

Private to :mod:`bearingless.linear.eigen`, which re-exports everything here and is where to
import from. :func:`modes_from_eigenvectors` turns an eigen-solution of the
first-order form of [H79] Eq. (6) (``docs/theory.md`` §10) into :class:`Modes`: one
entry per complex-conjugate pair of eigenvalues (the one with ``omega > 0``) and one
per real eigenvalue, sorted by ``omega`` and then ``sigma``, each with its decay rate,
frequency, damping ratio, participation of the named degrees of freedom and a physical
label.

Sign convention ([H79], "Numerical Results and Discussion"): an eigenvalue is
``s = -sigma + i omega`` [1/s]; the mode is stable for ``sigma > 0``.

The same records serve the Floquet analysis (:mod:`bearingless.linear.floquet`), which
builds them with :func:`modes_from_eigenvectors`.

Two small compiled kernels (numba, :mod:`bearingless.jit`) do the arithmetic of a mode
set, where numpy's per-call overhead on 6 x 6 arrays was most of the cost: the order,
normalization and participation of :func:`modes_from_eigenvectors`
(``_sorted_normalized``) and the quadratic forms of :func:`motion_shares` (``_shares``).
Their numpy formulas are the test oracles (``tests/linear/test_modes.py``).
"""

from __future__ import annotations

import functools
import math
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import linear_sum_assignment

from ..arrays import frozen
from ..errors import BearinglessError
from ..jit import jit

__all__ = [
    "Mode",
    "Modes",
    "assign_motions",
    "damping_ratio",
    "modes_from_eigenvectors",
    "motion_shares",
    "number_duplicates",
]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


def damping_ratio(eigenvalues: ArrayLike) -> FloatArray:
    r"""Return the damping ratio of eigenvalues ``s = -sigma + i omega`` [-].

    Parameters
    ----------
    eigenvalues
        ``s`` [1/s], any shape; NaN where a mode is absent (a track of a sweep).

    Returns
    -------
    numpy.ndarray
        ``sigma / |s|``: ``+-1`` for a real root, 0 for ``s = 0`` (a neutral root, neither
        decaying nor oscillating), NaN where ``s`` is NaN.

    Notes
    -----
    .. math:: \zeta = \frac{\sigma}{|s|} = \frac{-\mathrm{Re}\, s}{|s|}

    Examples
    --------
    >>> damping_ratio([-3.0 + 4.0j, 0.0, complex("nan")]).tolist()
    [0.6, 0.0, nan]
    """
    s = np.asarray(eigenvalues, dtype=np.complex128)
    mag = np.abs(s)
    ratio = -s.real / np.where(mag > 0.0, mag, 1.0)
    return np.asarray(
        np.where(mag > 0.0, ratio, np.where(mag == 0.0, 0.0, np.nan)), dtype=np.float64
    )


@dataclass(frozen=True, slots=True, eq=False)
class Mode:
    """One mode of a linear system: an eigenvalue ``s = -sigma + i omega``.

    Attributes
    ----------
    label
        Physical name (``"lag"``, ``"lag 2"``, ``"body X"``), see :class:`Modes`.
    sigma
        Decay rate, ``-Re(s)`` [1/s]; positive is stable.
    omega
        Damped frequency, ``Im(s) >= 0`` [rad/s].
    damping_ratio
        ``sigma / |s|`` [-]; ``+-1`` for a real root, 0 for ``s = 0``.
    frequency_per_rev
        ``omega / Omega`` [-], or ``None`` without a rotor speed.
    participation
        Fraction of the weighted displacement content in each degree of freedom,
        summing to 1 (see :class:`Modes`).
    vector
        Displacement part of the eigenvector [per unit of each coordinate],
        normalized to unit weighted norm, the largest entry real and positive.
    motion
        Share of the mode's kinetic energy in each named motion (``"lag"``, ``"flap"``,
        ...; see :class:`Modes`), summing to 1; empty when the analysis gives none.
    """

    label: str
    sigma: float
    omega: float
    damping_ratio: float
    frequency_per_rev: float | None
    participation: Mapping[str, float]
    vector: ComplexArray
    motion: Mapping[str, float] = field(default_factory=dict)

    @property
    def eigenvalue(self) -> complex:
        """Return ``s = -sigma + i omega`` [1/s]."""
        return complex(-self.sigma, self.omega)

    def to_dict(self) -> dict[str, Any]:
        """Return the JSON record of the mode (no eigenvector).

        Returns
        -------
        dict
            Keys ``label, sigma [1/s], omega [rad/s], damping_ratio [-],
            frequency_per_rev [-] (or None), participation {dof name: fraction}``,
            and ``motion {motion name: fraction}`` when the analysis names motions.
        """
        record: dict[str, Any] = {
            "label": self.label,
            "sigma": float(self.sigma),
            "omega": float(self.omega),
            "damping_ratio": float(self.damping_ratio),
            "frequency_per_rev": (
                None if self.frequency_per_rev is None else float(self.frequency_per_rev)
            ),
            "participation": {k: float(v) for k, v in self.participation.items()},
        }
        if self.motion:
            record["motion"] = {k: float(v) for k, v in self.motion.items()}
        return record


@dataclass(frozen=True, slots=True, eq=False)
class Modes:
    r"""Modes of a linear system, sorted by frequency and then decay rate.

    Attributes
    ----------
    eigenvalues
        ``s_j = -sigma_j + i omega_j`` [1/s], shape ``(n_modes,)``, ``omega_j >= 0``.
    vectors
        Displacement parts of the eigenvectors, shape ``(n_dof, n_modes)``,
        normalized so that ``sum_i w_i |v_ij|^2 = 1``.
    participation
        Shape ``(n_modes, n_dof)``, rows summing to 1.
    dof_names
        Names of the displacement coordinates, in the order of ``vectors``.
    weights
        ``w_i`` [kg or kg m^2, per the coordinate], the weights of the participation.
    labels
        Physical label of each mode.
    rotor_speed
        ``Omega`` [rad/s] for ``frequency_per_rev``, or ``None``.
    motion_names
        Names of the motions that the kinetic energy is split into (empty when the
        analysis gives none).
    motion
        Shape ``(n_modes, len(motion_names))``, rows summing to 1: each mode's share of
        kinetic energy in each motion (:func:`motion_shares`). The analyses name
        their modes from it (``docs/theory.md``, "Mode names").

    Notes
    -----
    The participation of coordinate ``i`` in mode ``j`` is

    .. math:: p_{ij} = \frac{w_i |v_{ij}|^2}{\sum_k w_k |v_{kj}|^2},

    with ``v`` the displacement part of the eigenvector and ``w_i = M_ii`` by default:
    ``w_i |v_i|^2`` has the units of kinetic energy per ``omega^2`` for every kind of
    coordinate (translation in m with a mass in kg, rotation in rad with an inertia
    in kg m^2), so fractions of different kinds add up meaningfully. Rescaling a
    coordinate, ``q_i = a q'_i`` with its equation (Lagrange's equations transform by
    congruence, ``M' = D M D``), leaves ``p`` unchanged.

    Built by :func:`modes_from_eigenvectors`, a mode's label is the caller's physical
    name of its dominant coordinate (largest ``p_ij``), or the coordinate name itself
    when the mapping has none; the rotor analyses replace it with the name of the
    motion that carries the mode's kinetic energy (:func:`assign_motions`). When
    several modes get the same label, the second and later in frequency order get
    the suffixes `` 2``, `` 3``, ...; a unique label carries no suffix.
    """

    eigenvalues: ComplexArray
    vectors: ComplexArray
    participation: FloatArray
    dof_names: tuple[str, ...]
    weights: FloatArray
    labels: tuple[str, ...]
    rotor_speed: float | None = None
    motion_names: tuple[str, ...] = ()
    motion: FloatArray = field(default_factory=lambda: np.zeros((0, 0)))

    @property
    def sigma(self) -> FloatArray:
        """Decay rates ``-Re(s)`` [1/s]."""
        return np.asarray(-self.eigenvalues.real, dtype=np.float64)

    @property
    def omega(self) -> FloatArray:
        """Damped frequencies ``Im(s)`` [rad/s]."""
        return np.asarray(self.eigenvalues.imag, dtype=np.float64)

    @property
    def damping_ratio(self) -> FloatArray:
        """``sigma / |s|`` [-], 0 where ``s = 0`` (:func:`damping_ratio`)."""
        return damping_ratio(self.eigenvalues)

    @property
    def frequency_per_rev(self) -> FloatArray | None:
        """``omega / Omega`` [-], or ``None`` without a rotor speed."""
        if self.rotor_speed is None:
            return None
        return np.asarray(self.omega / self.rotor_speed, dtype=np.float64)

    def __len__(self) -> int:
        return int(self.eigenvalues.size)

    def __getitem__(self, j: int) -> Mode:
        n = len(self)
        if not -n <= j < n:
            raise IndexError(f"mode index {j} out of range for {n} modes")
        s = complex(self.eigenvalues[j])
        ratio = self.damping_ratio[j]
        fpr = self.frequency_per_rev
        return Mode(
            label=self.labels[j],
            sigma=-s.real,
            omega=s.imag,
            damping_ratio=float(ratio),
            frequency_per_rev=None if fpr is None else float(fpr[j]),
            participation=dict(zip(self.dof_names, self.participation[j].tolist(), strict=True)),
            vector=self.vectors[:, j].copy(),
            motion=(
                dict(zip(self.motion_names, self.motion[j].tolist(), strict=True))
                if self.motion_names
                else {}
            ),
        )

    def to_dict(self) -> dict[str, Any]:
        """Return the JSON record of all modes.

        Returns
        -------
        dict
            ``{"rotor_speed": Omega [rad/s] or None, "dof_names": [...],
            "modes": [Mode.to_dict(), ...]}``.
        """
        return {
            "rotor_speed": None if self.rotor_speed is None else float(self.rotor_speed),
            "dof_names": list(self.dof_names),
            "modes": [self[j].to_dict() for j in range(len(self))],
        }

    def take(self, indices: Sequence[int] | NDArray[np.intp]) -> Modes:
        """Return a new :class:`Modes` with the modes ``indices``, in that order.

        Parameters
        ----------
        indices
            Mode indices into this object.

        Returns
        -------
        Modes
            The selected modes; labels kept as they are (no renumbering), so a
            tracked sweep keeps its names.
        """
        idx = np.asarray(indices, dtype=np.intp)
        return Modes(
            eigenvalues=frozen(self.eigenvalues[idx]),
            vectors=frozen(self.vectors[:, idx]),
            participation=frozen(self.participation[idx]),
            dof_names=self.dof_names,
            weights=self.weights,
            labels=tuple(self.labels[i] for i in idx.tolist()),
            rotor_speed=self.rotor_speed,
            motion_names=self.motion_names,
            motion=frozen(self.motion[idx]) if self.motion_names else self.motion,
        )


def modes_from_eigenvectors(
    eigenvalues: ArrayLike,
    vectors: ArrayLike,
    *,
    dof_names: Sequence[str],
    weights: ArrayLike,
    labels: Mapping[str, str] | None = None,
    rotor_speed: float | None = None,
) -> Modes:
    """Build :class:`Modes` from representative eigenvalues and displacement vectors.

    Parameters
    ----------
    eigenvalues
        ``s_j`` [1/s], one per mode (the ``omega >= 0`` member of each conjugate
        pair, and the real roots); a negative ``Im(s)`` is folded onto its conjugate.
    vectors
        Displacement parts of the eigenvectors, shape ``(n_dof, n_modes)``.
    dof_names
        Names of the ``n_dof`` coordinates, distinct.
    weights
        Participation weights [kg, kg m^2], positive, shape ``(n_dof,)``.
    labels
        Physical label of each coordinate name.
    rotor_speed
        ``Omega`` [rad/s], positive, or ``None``.

    Returns
    -------
    Modes
        Sorted by ``omega``, then ``sigma``; vectors normalized and phased.

    Raises
    ------
    BearinglessError
        On inconsistent shapes, duplicate names, non-positive weights or rotor speed.
    """
    s = np.asarray(eigenvalues, dtype=np.complex128).ravel()
    V = np.asarray(vectors, dtype=np.complex128)
    names = tuple(dof_names)
    n_dof = len(names)
    if V.ndim != 2 or V.shape != (n_dof, s.size):
        raise BearinglessError(
            f"vectors: shape {V.shape} does not match {n_dof} dof names x {s.size} eigenvalues"
        )
    if len(set(names)) < n_dof:
        dup = [k for k, c in Counter(names).items() if c > 1]
        raise BearinglessError(f"dof_names: duplicate names {dup}")
    w = np.array(weights, dtype=np.float64).ravel()  # a copy: the result keeps it
    if w.shape != (n_dof,):
        raise BearinglessError(f"weights: shape {w.shape}, expected ({n_dof},)")
    if not (w > 0.0).all():
        bad = [names[i] for i in np.flatnonzero(~(w > 0.0)).tolist()]
        raise BearinglessError(
            f"weights: must be > 0 (kg or kg m^2), got {w[~(w > 0.0)].tolist()} for {bad}"
        )
    if rotor_speed is not None and not rotor_speed > 0.0:
        raise BearinglessError(f"rotor_speed = {rotor_speed} rad/s: must be > 0")

    # Sorted by omega, then sigma; normalized to unit weighted norm, the largest weighted
    # entry real and positive (a negative Im(s), which an eigen-solution's representatives
    # do not have, folded onto its conjugate).
    s, V, part, dominant = _sorted_normalized(s, np.ascontiguousarray(V), w)
    label_map = {} if labels is None else labels
    raw = ["state" if i < 0 else label_map.get(names[i], names[i]) for i in dominant.tolist()]
    # s, V, part and w are this function's own arrays: frozen without a copy
    return Modes(
        eigenvalues=_own(s),
        vectors=_own(V),
        participation=_own(part),
        dof_names=names,
        weights=_own(w),
        labels=number_duplicates(raw),
        rotor_speed=None if rotor_speed is None else float(rotor_speed),
    )


@jit
def _before(x: float, y: float) -> bool:
    """Return ``x < y`` in numpy's sort order (NaN after every number)."""
    return x < y or (y != y and x == x)


@jit
def _sorted_normalized(
    s: ComplexArray, V: ComplexArray, w: FloatArray
) -> tuple[ComplexArray, ComplexArray, FloatArray, NDArray[np.intp]]:
    """Return the modes sorted and normalized: ``s, V, part`` and the dominant coordinates.

    The order of ``numpy.lexsort((-s.real, s.imag))`` (stable; by ``omega``, then
    ``sigma``), after folding a negative ``Im(s)`` onto its conjugate (and conjugating its
    vector). The column ``v_j`` becomes ``v_j / (phase_j sqrt(sum_i w_i |v_ij|^2))``,
    ``phase_j`` the unit phase of its largest weighted entry, and ``part[j, i] = w_i
    |v_ij|^2 / sum_k w_k |v_kj|^2`` (:class:`Modes`, Notes); the dominant coordinate is
    that of the largest share, -1 for a mode without displacements (vector as given,
    shares zero). Compiled (numba): the twenty-five numpy calls it replaces cost ten times
    more on these small arrays; the same operations, so the same numbers to round-off.
    """
    n_dof, n_modes = V.shape
    folded = s.copy()
    for j in range(n_modes):
        if folded[j].imag < 0.0:
            folded[j] = folded[j].conjugate()
    order = np.arange(n_modes)
    for i in range(1, n_modes):  # insertion sort: stable, as lexsort
        k = order[i]
        j = i
        while j > 0:
            o = order[j - 1]
            im_k, im_o = folded[k].imag, folded[o].imag
            if _before(im_k, im_o) or (
                not _before(im_o, im_k) and _before(-folded[k].real, -folded[o].real)
            ):
                order[j] = o
                j -= 1
            else:
                break
        order[j] = k
    s_out = np.empty(n_modes, dtype=np.complex128)
    V_out = np.empty((n_dof, n_modes), dtype=np.complex128)
    part = np.zeros((n_modes, n_dof))
    dominant = np.full(n_modes, -1, dtype=np.intp)
    energy = np.empty(n_dof)
    for j in range(n_modes):
        src = order[j]
        s_out[j] = folded[src]
        flip = s[src].imag < 0.0
        total = 0.0
        peak = 0
        for i in range(n_dof):
            v = V[i, src].conjugate() if flip else V[i, src]
            V_out[i, j] = v
            a = abs(v)
            energy[i] = w[i] * (a * a)
            total += energy[i]
            if energy[i] > energy[peak]:
                peak = i
        if not total > 0.0:
            continue
        scale = V_out[peak, j] / abs(V_out[peak, j])
        scale *= math.sqrt(total)
        best = 0
        for i in range(n_dof):
            part[j, i] = energy[i] / total
            if part[j, i] > part[j, best]:
                best = i
            V_out[i, j] /= scale
        dominant[j] = best
    return s_out, V_out, part, dominant


def _own(a: NDArray[Any]) -> NDArray[Any]:
    """Return ``a``, an array made here and referenced nowhere else, made read-only."""
    a.setflags(write=False)
    return a


def number_duplicates(raw: Sequence[str]) -> tuple[str, ...]:
    """Suffix the second and later occurrences of a label: lag, lag 2, lag 3.

    Parameters
    ----------
    raw
        Labels in the order of the modes (frequency order).

    Returns
    -------
    tuple of str
        The labels, a repeated one suffixed `` 2``, `` 3``, ... from its second
        occurrence; a unique one unchanged.

    Examples
    --------
    >>> number_duplicates(["lag", "flap", "lag"])
    ('lag', 'flap', 'lag 2')
    """
    if len(set(raw)) == len(raw):
        return tuple(raw)
    counts = Counter(raw)
    seen: Counter[str] = Counter()
    out = []
    for lab in raw:
        seen[lab] += 1
        out.append(lab if counts[lab] == 1 or seen[lab] == 1 else f"{lab} {seen[lab]}")
    return tuple(out)


def motion_shares(
    vectors: ArrayLike,
    energy: ArrayLike,
    eigenvalues: ArrayLike | None = None,
    states: Sequence[bool] | None = None,
) -> FloatArray:
    r"""Return each mode's share of kinetic energy in each motion.

    Parameters
    ----------
    vectors
        Displacement parts of the eigenvectors, shape ``(n_dof, n_modes)``.
    energy
        Kinetic-energy matrices of the motions, shape ``(n_motions, n_dof, n_dof)``,
        real symmetric: of the displacements' rates [kg, kg m^2], or, for a motion
        of ``states``, of the states' values [J].
    eigenvalues
        ``s_j`` [1/s] of the modes; needed with ``states``.
    states
        For each motion, whether it is a first-order state's (inflow: the air moves
        with the value of the state, not with its rate).

    Returns
    -------
    numpy.ndarray
        Shape ``(n_modes, n_motions)``, rows summing to 1 (a mode with no kinetic
        energy gets zeros).

    Notes
    -----
    .. math:: e_{jf} = \frac{\max(0, k_{jf})}{\sum_g \max(0, k_{jg})}, \qquad
              k_{jf} = |s_j|^2\,\mathrm{Re}(\bar v_j \cdot E_f v_j)
              \ \text{(displacements)}, \quad
              \mathrm{Re}(\bar v_j \cdot E_f v_j)\ \text{(states)},

    twice the kinetic energy of the mode ``v_j e^{s_j t}`` at its magnitude (without
    states, the factor :math:`|s_j|^2` is common and left out; a root ``s = 0``
    takes 1). The split of a rigid body's energy into motions can carry small cross
    terms of either sign; a negative share (round-off size for the blades'
    thin-plate inertia) counts as zero.

    Examples
    --------
    >>> E = np.array([np.diag([2.0, 0.0]), np.diag([0.0, 1.0])])
    >>> motion_shares(np.array([[1.0], [1.0]]), E).round(4).tolist()
    [[0.6667, 0.3333]]
    """
    V = np.asarray(vectors, dtype=np.complex128)
    E = np.asarray(energy, dtype=np.float64)
    if V.ndim != 2 or E.ndim != 3 or E.shape[1:] != (V.shape[0], V.shape[0]):
        raise BearinglessError(
            f"motion_shares: energy of shape {E.shape} does not match vectors {V.shape}"
        )
    size2 = _NO_SCALING
    rates = _NO_FLAGS
    if states is not None and any(states):
        if eigenvalues is None or len(states) != E.shape[0]:
            raise BearinglessError(
                "motion_shares: states need the eigenvalues and one flag per motion"
            )
        size2 = np.abs(np.asarray(eigenvalues, dtype=np.complex128).ravel()) ** 2
        size2 = np.where(size2 > 0.0, size2, 1.0)
        rates = ~np.asarray(states, dtype=bool)
    return _shares(np.ascontiguousarray(V), np.ascontiguousarray(E), size2, rates)


_NO_SCALING = np.zeros(0)
_NO_FLAGS = np.zeros(0, dtype=np.bool_)


@jit
def _shares(
    V: ComplexArray, E: FloatArray, size2: FloatArray, rates: NDArray[np.bool_]
) -> FloatArray:
    r"""Return :func:`motion_shares` from ``|s_j|^2`` and the rate flags (none: no scaling).

    Compiled: loops for :math:`k_{jf} = \mathrm{Re}(\bar v_j \cdot E_f v_j)` instead of a
    batched complex matrix product and an ``einsum``, and the clipping and normalization
    of the Notes of :func:`motion_shares` (numba; the products summed in their own order:
    the same numbers to round-off).
    """
    n_dof, n_modes = V.shape
    n_motions = E.shape[0]
    e = np.zeros((n_modes, n_motions))
    for j in range(n_modes):
        total = 0.0
        for f in range(n_motions):
            acc = 0.0
            for d in range(n_dof):
                Ev = 0j
                for k in range(n_dof):
                    Ev += E[f, d, k] * V[k, j]
                acc += (V[d, j].conjugate() * Ev).real
            if size2.size and rates[f]:
                acc *= size2[j]
            if acc < 0.0:  # (a NaN stays NaN, as numpy.maximum keeps it)
                acc = 0.0
            e[j, f] = acc
            total += acc
        for f in range(n_motions):
            e[j, f] = e[j, f] / total if total > 0.0 else 0.0
    return e


#: Shares below this count as this in the product of :func:`assign_motions` (a share of
#: zero would make every assignment that uses it equally impossible).
_SMALLEST_SHARE = 1e-30


@functools.lru_cache(maxsize=32)
def _slots(capacity: tuple[int, ...]) -> NDArray[np.intp]:
    """Return the motion of each slot: motion ``f`` repeated ``capacity[f]`` times (read-only)."""
    slots = np.repeat(np.arange(len(capacity)), capacity)
    slots.setflags(write=False)
    return slots


def assign_motions(shares: ArrayLike, capacity: Sequence[int | None]) -> NDArray[np.intp]:
    r"""Return the motion that names each mode: the likeliest assignment, by count.

    Parameters
    ----------
    shares
        Kinetic-energy shares, shape ``(n_modes, n_motions)`` (:func:`motion_shares`).
    capacity
        How many modes each motion has: the number of coordinates it moves (a blade
        has two lag modes, two flap, one torsion, one axial); ``None`` for a motion
        of first-order states (inflow), whose states make real roots or pairs, so
        that their number of modes is not known: such motions name the modes left
        over when every other motion has its modes.

    Returns
    -------
    numpy.ndarray of intp
        Motion index of each mode.

    Notes
    -----
    The modes are assigned to the motions' slots, each motion receiving at most its
    capacity, so that the product of the assigned shares is largest: a linear
    assignment on :math:`\log e_{jf}` (:func:`scipy.optimize.linear_sum_assignment`).
    A mode then takes the motion in which it has the most energy unless another mode
    needs that motion's last slot more: the blade's torsion mode, whose kinetic
    energy is mostly the flapping it drives (about 0.9 flap against 0.1 torsion), is
    still the one torsion mode, because the two flap modes are nearly pure flap and
    no other mode has any torsion; a lag mode that flaps as much as it lags stays
    lag. The product, unlike the sum, lets a small share decide where no other mode
    has any, and, when every slot is filled, does not change if one motion's energies
    are all scaled by the same factor (the weight of the body against the blades, say).
    Modes beyond the total capacity are those of the first-order states (the shares of
    the states count as lost for the other motions, so a mode of the air is left over),
    named by the state with the most of their energy when the states together hold more
    of it than any other motion; otherwise, and without states, they are the second
    roots of overdamped pairs and take their largest share (massless states, without
    apparent mass, have no modes of their own).

    Examples
    --------
    Three modes and two motions of one mode each: the first mode is the likeliest
    owner of motion 0, the third of motion 1; the second, one too many, takes its
    largest share:

    >>> shares = [[0.9, 0.1], [0.8, 0.2], [0.6, 0.4]]
    >>> assign_motions(shares, [1, 1]).tolist()
    [0, 0, 1]
    """
    e = np.asarray(shares, dtype=np.float64)
    cap = [0 if c is None else int(c) for c in capacity]
    if e.ndim != 2 or e.shape[1] != len(cap) or min(cap, default=0) < 0:
        raise BearinglessError(
            f"assign_motions: shares of shape {e.shape} against {len(cap)} capacities "
            f"{list(capacity)}"
        )
    slots = _slots(tuple(cap))
    if slots.size >= e.shape[0] > 0 and None not in capacity:
        # every mode gets a slot (the bare blade): the assignment alone names them
        rows, cols = linear_sum_assignment(
            np.log(np.maximum(e[:, slots], _SMALLEST_SHARE)), maximize=True
        )
        out = np.empty(e.shape[0], dtype=np.intp)
        out[rows] = slots[cols]
        return out
    states = np.array([c is None for c in capacity], dtype=bool)
    left = np.argmax(e, axis=1) if e.shape[1] else np.zeros(e.shape[0], np.intp)
    if states.any() and not states.all():
        # a mode left over is the states' when they hold more of its energy than any
        # other motion (named by the state with the most), else the second root of an
        # overdamped pair: massless states (no apparent mass) have no modes of their own
        own = np.flatnonzero(states)[np.argmax(e[:, states], axis=1)]
        other = np.flatnonzero(~states)[np.argmax(e[:, ~states], axis=1)]
        theirs = e[:, states].sum(axis=1) >= e[:, ~states].max(axis=1)
        left = np.where(theirs, own, other)
    out = np.asarray(left, dtype=np.intp)
    if slots.size and e.shape[0]:
        score = np.log(np.maximum(e[:, slots], _SMALLEST_SHARE))
        rows, cols = linear_sum_assignment(score, maximize=True)
        out[rows] = slots[cols]
    return out
