r"""Mode tracking along a sweep: identities by eigenvector correlation.

Modes come out of each eigen-analysis sorted by frequency; along a sweep two modes
whose frequencies cross (a true crossing, orthogonal shapes) swap places in that
order, and two coupled modes veer (their frequencies approach and separate again
while their shapes exchange). A curve of the paper's kind (damping of one mode
against rotor speed, [H79] Figs. 13-17) needs the identity of each mode from point to
point.

Definition used here: a mode keeps its identity along the path on which its
eigenvector varies continuously with the swept parameter. Through a true crossing
the shape is kept and the frequency order swaps; through a veering the branch is
kept (the lower stays the lower) and the shape exchanges gradually. Modes of the same
shape (a rotor's regressing and progressing lag, which share one multiblade whirl
shape, MAC near 1) are told apart by their eigenvalues. A step that leaps
a narrow veering cannot tell it from a crossing by the shapes at its ends; such steps
(two tracks that swap their frequency order) and steps whose correlations are
ambiguous are refined by the caller's ``refine`` hook when given, else reported. A
veering needs the two eigenvalues nearly coincident in the complex plane, so a swap
counts only for a pair whose straight eigenvalue paths over the step come within
their combined movement of each other: two modes kept apart by their damping (the
lightly damped regressing lag and a heavily damped flap-body mode whose frequency it
crosses) cross without refinement, since with each moving less than their distance
they cannot meet within the step.

Between neighbouring points ``a`` and ``b`` the assignment minimizes (Hungarian
algorithm, ``scipy.optimize.linear_sum_assignment``) the cost

.. math::

    c_{ij} = 1 - \mathrm{MAC}_{ij}
             + \kappa \frac{|s_i - s_j|}{\max(|s_i|, |s_j|)},
    \qquad
    \mathrm{MAC}_{ij} = \frac{|v_i^H W u_j|^2}{(v_i^H W v_i)(u_j^H W u_j)},

with ``W`` the mass matrix (or the diagonal participation weights of the modes) and
``kappa`` the ``eigenvalue_weight``. (MAC: Allemang & Brown, "A correlation coefficient
for modal vector analysis", 1st IMAC, 1982.)

The module follows that order: one step's assignment (:func:`mac`, the cost, the
Hungarian assignment and the two tests of a step, :class:`Step`), its refinement
through intermediate points, and the tracks along the sweep (:func:`track`,
:class:`Tracking`) with their names (``docs/sweeps.md``, "Tracking").
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import scipy.optimize
from numpy.typing import ArrayLike, NDArray

from ..arrays import frozen
from ..errors import BearinglessError
from ..linear import Modes

__all__ = ["DEGENERATE_RTOL", "Step", "Tracking", "assignment", "mac", "memo_key", "track"]

FloatArray = NDArray[np.float64]
Refine = Callable[[float, float], Sequence[Modes]]

# --------------------------------------------------------------------------- one step

#: Modes of one point whose eigenvalues agree to this (relative) are degenerate: their
#: eigenvectors are any basis of a shared subspace and are not compared [-].
DEGENERATE_RTOL = 1e-8


def mac(a: Modes, b: Modes, mass: ArrayLike | None = None) -> FloatArray:
    r"""Return the modal assurance criterion between the modes of ``a`` and ``b`` [-].

    Parameters
    ----------
    a, b
        Modes over the same coordinates (``dof_names`` equal).
    mass
        ``W``: a full mass matrix [kg, kg m^2] over those coordinates; default the
        diagonal participation weights of ``a``.

    Returns
    -------
    numpy.ndarray
        Shape ``(len(a), len(b))``, entries in ``[0, 1]``.

    Raises
    ------
    BearinglessError
        If the coordinates differ or ``mass`` has the wrong shape.

    Notes
    -----
    .. math:: \mathrm{MAC}_{ij} = \frac{|v_i^H W u_j|^2}{(v_i^H W v_i)(u_j^H W u_j)}

    Examples
    --------
    >>> from bearingless.linear import second_order_modes
    >>> import numpy as np
    >>> m = second_order_modes(np.eye(2), np.zeros((2, 2)), np.diag([1.0, 4.0]), ["a", "b"])
    >>> np.round(mac(m, m), 12).tolist()
    [[1.0, 0.0], [0.0, 1.0]]
    """
    if a.dof_names != b.dof_names:
        raise BearinglessError(
            f"mac: the modes are over different coordinates {a.dof_names} and {b.dof_names}"
        )
    n = len(a.dof_names)
    if mass is None:
        W = np.diag(a.weights)
    else:
        W = np.asarray(mass, dtype=np.float64)
        if W.shape != (n, n):
            raise BearinglessError(f"mass: shape {W.shape}, expected ({n}, {n})")
    V, U = a.vectors, b.vectors
    cross = np.abs(V.conj().T @ W @ U) ** 2
    na = np.real(np.einsum("ij,ik,kj->j", V.conj(), W, V))
    nb = np.real(np.einsum("ij,ik,kj->j", U.conj(), W, U))
    denom = np.outer(na, nb)
    out = np.where(denom > 0.0, cross / np.where(denom > 0.0, denom, 1.0), 0.0)
    return np.asarray(np.clip(out, 0.0, 1.0), dtype=np.float64)


@dataclass(frozen=True, slots=True)
class Step:
    """The assignment across one step, from the modes of ``a`` to those of ``b``.

    Attributes
    ----------
    target
        ``target[i]``: the mode of ``b`` assigned to mode ``i`` of ``a`` (-1: none).
    mac
        MAC of each assigned pair [-] (NaN where none; through refined points, the
        smallest).
    ambiguous
        Whether a rival comes within ``margin`` of an assigned pair's cost.
    swap
        Whether two assigned modes that could have met reverse their frequency order.
    resolvable
        Whether a smaller step can resolve the ambiguity (a rival that is not alike
        the mode at one point).
    """

    target: NDArray[np.intp]
    mac: FloatArray
    ambiguous: bool
    swap: bool
    resolvable: bool = True


def _degenerate(s: NDArray[np.complex128]) -> NDArray[np.bool_]:
    size = np.abs(s)
    scale = np.maximum(np.maximum.outer(size, size), 1e-300)
    close = np.abs(np.subtract.outer(s, s)) <= DEGENERATE_RTOL * scale
    return np.asarray(close, dtype=np.bool_)


def _cost(
    M: FloatArray, sa: NDArray[np.complex128], sb: NDArray[np.complex128], weight: float
) -> FloatArray:
    """Return the assignment cost ``1 - MAC + kappa |s_i - s_j| / max(|s_i|, |s_j|)``."""
    scale = np.maximum(np.maximum(np.abs(sa)[:, None], np.abs(sb)[None, :]), 1e-300)
    return np.asarray(1.0 - M + weight * np.abs(sa[:, None] - sb[None, :]) / scale)


def _self_cost(a: Modes, mass: ArrayLike | None, eigenvalue_weight: float) -> FloatArray:
    """Return the assignment cost between the modes of one point (zero on the diagonal)."""
    return _cost(mac(a, a, mass), a.eigenvalues, a.eigenvalues, eigenvalue_weight)


def _swapped(
    sa: NDArray[np.complex128],
    sb: NDArray[np.complex128],
    target: NDArray[np.intp],
    deg_a: NDArray[np.bool_] | None = None,
    deg_b: NDArray[np.bool_] | None = None,
) -> bool:
    """Whether two assigned modes that could have met reverse their frequency order.

    A reversal counts only when the two eigenvalues come within their combined
    movement of each other on the straight paths from ``a`` to ``b``: a veering needs
    the pair nearly coincident in the complex plane, and a pair kept apart by its
    damping (a lag mode crossing the frequency of a heavily damped flap mode) cannot
    veer within a step over which each moves less than that distance (module notes).
    """
    if _order_kept(sa.imag.tolist(), sb.imag.tolist(), target.tolist()):
        return False  # the common case
    rows = np.flatnonzero(target >= 0)
    cols = target[rows]
    om_a, om_b = sa.imag[rows], sb.imag[cols]
    order = np.argsort(om_a, kind="stable")
    if np.all(np.diff(om_b[order]) > 0.0):  # kept, with a NaN frequency (sorted last)
        return False
    before = np.sign(om_a[:, None] - om_a[None, :])
    after = np.sign(om_b[:, None] - om_b[None, :])
    deg_a = _degenerate(sa) if deg_a is None else deg_a
    deg_b = _degenerate(sb) if deg_b is None else deg_b
    tied = deg_a[np.ix_(rows, rows)] | deg_b[np.ix_(cols, cols)]
    reversed_ = (before * after < 0) & ~tied
    if not np.any(reversed_):
        return False
    # distance of the straight paths: |d0 + t (d1 - d0)|, minimum over t in [0, 1]
    xa, xb = sa[rows], sb[cols]
    d0 = xa[:, None] - xa[None, :]
    dd = (xb[:, None] - xb[None, :]) - d0
    t = np.clip(-np.real(d0 * np.conj(dd)) / np.maximum(np.abs(dd) ** 2, 1e-300), 0.0, 1.0)
    closest = np.abs(d0 + t * dd)
    moved = np.abs(xb - xa)
    reach = moved[:, None] + moved[None, :]
    return bool(np.any(reversed_ & (closest <= reach)))


def _order_kept(om_a: list[float], om_b: list[float], target: list[int]) -> bool:
    """Whether the assigned modes of ``b`` keep the frequency order of theirs in ``a``.

    ``om_b[target[i]]`` increases strictly along ``om_a`` sorted stably (on Python
    floats: ``np.argsort(kind="stable")`` and ``np.diff(...) > 0`` of the same numbers;
    False with a NaN, which ``sorted`` does not order as numpy does: the caller asks
    numpy then).
    """
    pairs = [(a, om_b[t]) for a, t in zip(om_a, target, strict=True) if t >= 0]
    if any(math.isnan(a) for a, _ in pairs):
        return False
    after = [b for _, b in sorted(pairs, key=lambda ab: ab[0])]
    return all(y - x > 0.0 for x, y in itertools.pairwise(after))


def _compose(first: Step, second: Step) -> Step:
    """Return the step through an intermediate point: ``first`` then ``second``.

    The MAC of a pair is the smaller of its two steps; the swap is judged by the caller
    on the end points.
    """
    target = np.where(first.target >= 0, second.target[np.maximum(first.target, 0)], -1)
    target = np.asarray(target, dtype=np.intp)
    sec = np.where(first.target >= 0, second.mac[np.maximum(first.target, 0)], np.nan)
    return Step(
        target=target,
        mac=np.fmin(first.mac, sec),
        ambiguous=first.ambiguous or second.ambiguous,
        swap=False,
        resolvable=first.resolvable or second.resolvable,
    )


def assignment(
    a: Modes,
    b: Modes,
    *,
    mass: ArrayLike | None = None,
    eigenvalue_weight: float = 0.5,
    margin: float = 0.1,
) -> Step:
    """Return the assignment of one step, for the ``memo`` of :func:`track`.

    Parameters
    ----------
    a, b
        Modes at two neighbouring points.
    mass, eigenvalue_weight, margin
        As :func:`track` (its defaults); the memo must be used with the same.

    Returns
    -------
    Step
        Unrefined; store it as ``memo[memo_key(a, b)]``.

    Notes
    -----
    Minimizes the cost ``c_ij`` of the module notes (``scipy.optimize.linear_sum_assignment``);
    the step is ambiguous when a rival, not degenerate with the pair, comes within
    ``margin`` of an assigned pair's cost, resolvable when that rival is not alike the
    mode at one point, and a swap when two modes that could have met reverse their
    frequency order (:func:`_swapped`).
    """
    M = mac(a, b, mass)
    sa, sb = a.eigenvalues, b.eigenvalues
    cost = _cost(M, sa, sb, eigenvalue_weight)
    rows, cols = scipy.optimize.linear_sum_assignment(cost)
    target = np.full(len(a), -1, dtype=np.intp)
    target[rows] = cols
    values = np.full(len(a), np.nan)
    values[rows] = M[rows, cols]
    deg_a, deg_b = _degenerate(sa), _degenerate(sb)
    # rivals of each assigned pair (i, j): modes of b for i, of a for j, within the
    # margin of c_ij and not degenerate with j (resp. i)
    c_ij = cost[rows, cols][:, None] + margin
    close_b = (cost[rows] < c_ij) & ~deg_b[cols]
    close_a = np.less(cost[:, cols].T, c_ij) & ~deg_a[rows]
    ambiguous = bool(close_b.any() or close_a.any())
    resolvable = False
    if ambiguous:
        # A rival alike the assigned mode at one point (shapes and eigenvalues within
        # the margin) stays a rival at any step: refining cannot separate them.
        alike_a = _self_cost(a, mass, eigenvalue_weight) < margin
        alike_b = _self_cost(b, mass, eigenvalue_weight) < margin
        resolvable = bool(np.any(close_b & ~alike_b[cols]) or np.any(close_a & ~alike_a[rows]))
    return Step(
        target=target,
        mac=values,
        ambiguous=ambiguous,
        swap=_swapped(sa, sb, target, deg_a, deg_b),
        resolvable=resolvable,
    )


def memo_key(a: Modes, b: Modes) -> tuple[int, int]:
    """Return the key of the step from ``a`` to ``b`` in the ``memo`` of :func:`track`.

    Parameters
    ----------
    a, b
        Modes at two neighbouring points (kept alive while the memo is used).

    Returns
    -------
    tuple
        Their identities.
    """
    return (id(a), id(b))


# --------------------------------------------------------------------------- refinement


def _needs_refinement(step: Step) -> bool:
    """Whether a smaller step could change the assignment: a resolvable ambiguity or a swap."""
    return (step.ambiguous and step.resolvable) or step.swap


@dataclass(frozen=True, slots=True)
class _Steps:
    """How :func:`track` assigns its steps: the cost's settings, the memo, the refinement."""

    mass: ArrayLike | None
    eigenvalue_weight: float
    margin: float
    refine: Refine | None
    max_depth: int
    memo: dict[Any, Any] | None
    #: the modes of the intermediate points, kept alive while the memo is used: its keys
    #: are identities (:func:`memo_key`), which a freed object's successor would reuse
    alive: list[Modes] = field(default_factory=list)

    def assign(self, a: Modes, b: Modes) -> Step:
        """Return the assignment from ``a`` to ``b``, once per ``memo``."""
        key = memo_key(a, b)
        if self.memo is not None and key in self.memo:
            known: Step = self.memo[key]
            return known
        step = assignment(
            a, b, mass=self.mass, eigenvalue_weight=self.eigenvalue_weight, margin=self.margin
        )
        if self.memo is not None:
            self.memo[key] = step
        return step

    def across(self, a: Modes, b: Modes, pa: float, pb: float, depth: int = 0) -> tuple[Step, bool]:
        """Return the step from ``a`` to ``b``, through intermediate points where it needs.

        A step that needs refinement (:func:`_needs_refinement`) and is less than
        ``max_depth`` levels deep is the composition of the steps through the modes
        ``refine(pa, pb)`` gives, each refined the same way; its swap is judged on its
        end points. The flag says whether ``refine`` was called for it.
        """
        step = self.assign(a, b)
        refine = self.refine
        if refine is None or depth >= self.max_depth or not _needs_refinement(step):
            return step, False
        middle = list(refine(pa, pb))
        self.alive.extend(middle)
        if not middle:
            return step, True
        values = [pa, *np.linspace(pa, pb, len(middle) + 2)[1:-1].tolist(), pb]
        chain = [a, *middle, b]
        out, _ = self.across(chain[0], chain[1], values[0], values[1], depth + 1)
        for k in range(1, len(chain) - 1):
            inner, _ = self.across(chain[k], chain[k + 1], values[k], values[k + 1], depth + 1)
            out = _compose(out, inner)
        # judged on the end points: an intermediate point exactly at a crossing is a tie
        return replace(out, swap=_swapped(a.eigenvalues, b.eigenvalues, out.target)), True


# --------------------------------------------------------------------------- tracks


@dataclass(frozen=True, slots=True, eq=False)
class Tracking:
    """Identities of the modes along a sweep.

    Attributes
    ----------
    parameters
        Swept parameter at each point (indices when none was given).
    order
        Shape ``(n_points, n_tracks)``: index in ``sweep[p]`` of track ``t``, ``-1``
        where the track is absent (a pair that became two real roots, or back).
    eigenvalues
        Shape ``(n_points, n_tracks)``: ``s = -sigma + i omega`` [1/s] of each track,
        NaN where absent.
    labels
        Name of each track: the label it carries at the most points (:func:`_names`).
    mac
        Shape ``(n_points - 1, n_tracks)``: MAC of the assignment across step ``p``
        (through the refined points, the smallest), NaN where absent.
    ambiguous
        Steps ``p`` (between points ``p`` and ``p + 1``) whose correlations stayed
        ambiguous after any refinement.
    swaps
        Steps across which two tracks swapped their frequency order (a crossing, or a
        veering the step leapt), after any refinement.
    refined
        Steps at which ``refine`` was called.
    """

    parameters: FloatArray
    order: NDArray[np.intp]
    eigenvalues: NDArray[np.complex128]
    labels: tuple[str, ...]
    mac: FloatArray
    ambiguous: tuple[int, ...]
    swaps: tuple[int, ...]
    refined: tuple[int, ...]

    @property
    def sigma(self) -> FloatArray:
        """Decay rate of each track at each point [1/s] (NaN where absent)."""
        return np.asarray(-self.eigenvalues.real, dtype=np.float64)

    @property
    def omega(self) -> FloatArray:
        """Frequency of each track at each point [rad/s] (NaN where absent)."""
        return np.asarray(self.eigenvalues.imag, dtype=np.float64)

    def tracked(self, sweep: Sequence[Modes]) -> list[Modes]:
        """Return the sweep's modes reordered by track and relabelled by track label.

        Parameters
        ----------
        sweep
            The sequence of :class:`Modes` that was tracked.

        Returns
        -------
        list of Modes
            One per point, the modes of the tracks present there, in track order.
        """
        out = []
        for p, modes in enumerate(sweep):
            present = np.flatnonzero(self.order[p] >= 0)
            picked = modes.take(self.order[p, present])
            out.append(
                Modes(
                    eigenvalues=picked.eigenvalues,
                    vectors=picked.vectors,
                    participation=picked.participation,
                    dof_names=picked.dof_names,
                    weights=picked.weights,
                    labels=tuple(self.labels[t] for t in present.tolist()),
                    rotor_speed=picked.rotor_speed,
                )
            )
        return out


def track(
    sweep: Sequence[Modes],
    parameters: ArrayLike | None = None,
    *,
    mass: ArrayLike | None = None,
    eigenvalue_weight: float = 0.5,
    margin: float = 0.1,
    refine: Refine | None = None,
    max_depth: int = 4,
    memo: dict[Any, Any] | None = None,
) -> Tracking:
    """Assign identities to the modes of a sweep.

    Parameters
    ----------
    sweep
        :class:`Modes` at each point, over the same coordinates.
    parameters
        Swept parameter at each point [its unit]; default the point indices.
    mass
        Mass matrix for the MAC [kg, kg m^2]; default the modes' diagonal weights.
    eigenvalue_weight
        ``kappa``: weight of the relative eigenvalue distance in the cost [-].
    margin
        A step is ambiguous when, for an assigned pair ``(i, j)``, another mode of
        either point (not degenerate with ``i`` or ``j``) has a cost within ``margin``
        of ``c_ij`` [-]: the shapes alone cannot separate a rotor's regressing and
        progressing modes, which share one multiblade whirl shape, so the cost (shape
        and eigenvalue) decides.
    refine
        ``refine(p_a, p_b) -> [Modes, ...]``: the modes at intermediate parameter
        values, equally spaced strictly between ``p_a`` and ``p_b``, in order. Called
        for ambiguous steps and for steps where two tracks swap frequency order,
        recursively to ``max_depth`` levels.
    max_depth
        Deepest refinement [-].
    memo
        A dict kept by the caller between calls on the same :class:`Modes` objects
        (kept alive meanwhile: the key is their identity) with the same ``mass``,
        ``eigenvalue_weight`` and ``margin``: the assignment of a step is computed once.

    Returns
    -------
    Tracking
        Track table, with the steps refined and the ones still ambiguous.

    Raises
    ------
    BearinglessError
        If the sweep is empty, the parameters do not match it, or the coordinates differ.

    Notes
    -----
    Degenerate modes of one point (equal eigenvalues, for example a symmetric rotor's
    collective and differential modes) are assigned like the others but not counted
    as ambiguous among themselves: their eigenvectors are an arbitrary basis of one
    subspace, and no step size changes that.
    """
    params = _sweep_parameters(sweep, parameters)
    steps = _Steps(mass, eigenvalue_weight, margin, refine, max_depth, memo)
    # one column per track: its mode at each point (-1: absent), the MAC of each step
    columns: list[list[int]] = [[i] for i in range(len(sweep[0]))]
    macs: list[list[float]] = [[] for _ in columns]
    ambiguous: list[int] = []
    swaps: list[int] = []
    refined: list[int] = []
    for p in range(len(sweep) - 1):
        step, was_refined = steps.across(
            sweep[p], sweep[p + 1], float(params[p]), float(params[p + 1])
        )
        if was_refined:
            refined.append(p)
        if step.ambiguous:
            ambiguous.append(p)
        if step.swap:
            swaps.append(p)
        _follow(columns, macs, step, p, len(sweep[p + 1]))
    order = np.array(columns, dtype=np.intp).T
    mac_table = np.array(macs, dtype=np.float64).T.reshape(len(sweep) - 1, len(columns))
    return Tracking(
        parameters=frozen(params),
        order=frozen(order),
        eigenvalues=frozen(_eigenvalues_along(order, sweep)),
        labels=tuple(_names(order, sweep)),
        mac=frozen(mac_table),
        ambiguous=tuple(ambiguous),
        swaps=tuple(swaps),
        refined=tuple(refined),
    )


def _sweep_parameters(sweep: Sequence[Modes], parameters: ArrayLike | None) -> FloatArray:
    """Return the swept parameter at each point (the indices by default), checked."""
    if len(sweep) == 0:
        raise BearinglessError("track: the sweep is empty")
    params = (
        np.arange(len(sweep), dtype=np.float64)
        if parameters is None
        else np.asarray(parameters, dtype=np.float64).ravel()
    )
    if params.size != len(sweep):
        raise BearinglessError(
            f"parameters: {params.size} values for a sweep of {len(sweep)} points"
        )
    return params


def _follow(
    columns: list[list[int]], macs: list[list[float]], step: Step, p: int, n_next: int
) -> None:
    """Extend every track across step ``p``, in place; a mode no track reaches starts one.

    A track present at point ``p`` continues with its mode's ``target`` (absent from
    there on if it has none), with the MAC of the pair; the ``n_next`` modes of point
    ``p + 1`` that no track reached start new tracks, absent before.
    """
    claimed = set()
    for t, col in enumerate(columns):
        i = col[-1]
        j = int(step.target[i]) if i >= 0 else -1
        col.append(j)
        macs[t].append(float(step.mac[i]) if i >= 0 and j >= 0 else np.nan)
        if j >= 0:
            claimed.add(j)
    for j in range(n_next):
        if j not in claimed:
            columns.append([-1] * (p + 1) + [j])
            macs.append([np.nan] * (p + 1))


def _eigenvalues_along(order: NDArray[np.intp], sweep: Sequence[Modes]) -> NDArray[np.complex128]:
    """Return the eigenvalue of each track at each point, NaN where absent."""
    eig = np.full(order.shape, np.nan + 0j)
    for p, modes in enumerate(sweep):
        present = order[p] >= 0
        eig[p, present] = modes.eigenvalues[order[p, present]]
    return eig


def _names(order: NDArray[np.intp], sweep: Sequence[Modes]) -> list[str]:
    """Name each track by the label it carries at the most points, one name per track.

    A mode's label is that of its largest participation at one point, so a track
    through a coupling changes label (the regressing lag is "body pitch 2" where it
    couples with the body). Its name is its majority label: the (track, label) pairs
    are taken in order of count (then of the point where the track first carries the
    label, then of the track), each label named once. A track whose labels are all
    taken keeps its most common one numbered ``"flap (2)"``, the next free number.
    """
    counts: list[dict[str, tuple[int, int]]] = []
    for t in range(order.shape[1]):
        seen: dict[str, tuple[int, int]] = {}
        for p in np.flatnonzero(order[:, t] >= 0).tolist():
            label = sweep[p].labels[order[p, t]]
            n, first = seen.get(label, (0, p))
            seen[label] = (n + 1, first)
        counts.append(seen)
    pairs = sorted(
        (-n, first, t, label) for t, seen in enumerate(counts) for label, (n, first) in seen.items()
    )
    names: list[str | None] = [None] * len(counts)
    taken: set[str] = set()
    for _, _, t, label in pairs:
        if names[t] is None and label not in taken:
            names[t] = label
            taken.add(label)
    for t, name in enumerate(names):
        if name is None:
            best = min(counts[t], key=lambda x: (-counts[t][x][0], counts[t][x][1]))
            k = 2
            while f"{best} ({k})" in taken:
                k += 1
            names[t] = f"{best} ({k})"
            taken.add(f"{best} ({k})")
    return [str(n) for n in names]
