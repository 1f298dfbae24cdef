"""The multiple-shooting state of the flexbeam and its Newton solvers.

:class:`Shooting` holds the multiple-shooting unknowns on one grid and drives the
compiled equations of :mod:`bearingless.flexbeam.kernel`: damped Newton, chord steps with
a neighbour's Jacobian, the exact tip stiffness by the implicit function theorem, and
the solution (``docs/theory.md`` §4.2, "Multiple shooting" and "Newton, continuation,
cold poses"; §4.5). With it: the segments laid on a grid (:func:`segment_nodes`,
:data:`KL_PER_SEGMENT`), the Newton status codes and the load :func:`continuation` of the
solvers.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from ..errors import ConvergenceError
from ..frames import cross
from . import kernel
from .grid import Grid
from .solution import FlexbeamSolution

__all__ = [
    "CONVERGED",
    "DIVERGED",
    "KL_PER_SEGMENT",
    "MAX_ITER",
    "NO_POSE",
    "TABLEAU",
    "Shooting",
    "continuation",
    "one_segment",
    "segment_nodes",
    "stage_compliances",
]

Array = NDArray[np.float64]

#: Runge-Kutta tableau used along the flexbeam (chosen by measurement, docs/performance.md).
TABLEAU = kernel.RK8

#: Newton status codes.
CONVERGED, MAX_ITER, DIVERGED = kernel.CONVERGED, kernel.MAX_ITER, kernel.DIVERGED

#: The tip pose target of a ``LOADS`` system, which has none: ``(r_t, C_t)``.
NO_POSE = (np.zeros(3), np.eye(3))

#: Shooting segments per unit of ``k l = l sqrt(|F| / EI_min)``: Newton's basin for one
#: segment shrinks like ``exp(-k l_segment)`` (the tensioned beam's growing modes).
KL_PER_SEGMENT = 2.5


def segment_nodes(g: Grid, force: float) -> NDArray[np.int64]:
    """Return the node index of each segment boundary for a tip force magnitude [N]."""
    n = g.nodes.size - 1
    # on Python floats (numpy's numbers): an infinite force takes every step, a NaN one
    x = min(g.length * math.sqrt(abs(force) / g.ei_bending) / KL_PER_SEGMENT, n)
    return _split(n, 1 if math.isnan(x) else max(1, math.ceil(x)))


def one_segment(g: Grid) -> NDArray[np.int64]:
    """Return the nodes ``(0, n)`` of a single shooting segment on ``g`` (read-only)."""
    return _split(g.nodes.size - 1, 1)


@functools.lru_cache(maxsize=256)
def _split(n: int, count: int) -> NDArray[np.int64]:
    """Return ``count + 1`` node indices splitting ``n`` steps into near-equal segments."""
    sn = np.unique(np.round(np.linspace(0, n, count + 1)).astype(np.int64))
    sn.setflags(write=False)
    return sn


def stage_compliances(g: Grid, c: Array) -> Array:
    """Return the compliances at the stage points ``c`` of every step of ``g``, once per grid.

    :func:`bearingless.flexbeam.kernel.stage_compliances`, kept in ``g.stages`` (read-only).
    """
    key = c.tobytes()
    comp: Array | None = g.stages.get(key)
    if comp is None:
        comp = kernel.stage_compliances(g.nodes, g.seg, g.st, g.tab, c)
        comp.setflags(write=False)
        g.stages[key] = comp
    return comp


#: A chord step must reduce the residual at least by this factor, else Newton takes over
#: (a chord step costs a quarter of a Newton step).
CHORD_CONTRACTION = 0.1


@functools.lru_cache(maxsize=64)
def _pose_rhs(S: int, length: float) -> Array:
    """Return ``-dR/d(u_t, phi_t)`` (9 S - 3, 6) of the scaled ``POSE`` system (at ``R = I``)."""
    n, row = 9 * S - 3, 9 * (S - 1)
    B = np.zeros((n, 6))
    B[row : row + 3, 0:3] = np.eye(3) / length
    B[row + 3 : row + 6, 3:6] = np.eye(3)
    B.setflags(write=False)
    return B


#: The stiffness returned with a failed solve.
_NAN_STIFFNESS = np.full((6, 6), np.nan)
_NAN_STIFFNESS.setflags(write=False)


class Shooting:
    """Multiple-shooting unknowns and work arrays on one grid (mutable, internal only).

    The unknowns are the start states ``(Rs[k], Cs[k], Ms[k])`` of the ``S`` segments
    (the root's ``Rs[0] = 0, Cs[0] = C_hub_root`` fixed) and the tip force ``F``; an
    integration writes the node states ``ys``, the segment end states ``yend`` and
    their sensitivities ``Yend`` (:func:`bearingless.flexbeam.kernel.integrate_segments`).
    """

    def __init__(self, g: Grid, sn: NDArray[np.int64]) -> None:
        S = sn.size - 1
        self.g, self.sn, self.S = g, sn, S
        self.Rs = np.zeros((S, 3))
        self.Cs = np.empty((S, 3, 3))
        self.Ms = np.zeros((S, 3))
        self.F = np.zeros(3)
        self.ys = np.empty((g.nodes.size, kernel.N_STATE))
        self.yend = np.empty((S, kernel.N_STATE))
        self.Yend = np.zeros((S, kernel.N_DIR, kernel.N_STATE))
        #: the state ``(r, C, m)`` (15,) at the tip after the last integration (a view)
        self.tip_state: Array = self.yend[-1]
        A, b, c = TABLEAU
        # the arguments of every integration (the arrays are updated in place)
        self._segments = (g.nodes, stage_compliances(g, c), A, b, sn, self.Rs, self.Cs, self.Ms)

    def start(
        self, F: Array, M: Array, guess: FlexbeamSolution | None, r_tip: Array | None = None
    ) -> None:
        """Set the unknowns from a guessed shape, moments by transferring ``(F, M)``.

        ``(F, M)`` act at ``r_tip`` [m] (default the guess's tip, else the undeformed
        tip).
        """
        g = self.g
        self.Rs[0] = 0.0
        self.Cs[0] = g.C0
        if self.S > 1:  # the interior shooting nodes
            k = self.sn[1:-1]
            if guess is not None and guess.stations.size == g.nodes.size:
                self.Rs[1:] = guess.positions[k]
                self.Cs[1:] = guess.rotations[k]
            else:  # the undeformed beam
                self.Rs[1:] = g.nodes[k, None] * g.C0[:, 0]
                self.Cs[1:] = g.C0
        if r_tip is None:
            r_tip = g.tip0 if guess is None else guess.positions[-1]
        self.F[:] = F
        # [H79] step 3 at every segment node: m_k = M + (r_tip - r_k) x F
        self.Ms[:] = M + (cross(r_tip, F) if self.S == 1 else cross(r_tip - self.Rs, F))

    def copy_from(self, other: Shooting) -> None:
        """Copy the segment states and the tip loads of ``other`` into this state."""
        self.Rs[:], self.Cs[:], self.Ms[:], self.F[:] = other.Rs, other.Cs, other.Ms, other.F

    def integrate(self, moments: bool, forces: bool) -> None:
        """Integrate the segments from their start states, with the sensitivities selected.

        ``moments``: to the start moments and rotations; ``forces``: to ``F``.
        """
        kernel.integrate_segments(
            *self._segments, self.F, moments, forces, self.ys, self.yend, self.Yend
        )

    def system(self, mode: int, M_tip: Array, r_t: Array, C_t: Array) -> tuple[Array, Array]:
        """Return the scaled residual and Jacobian of the last integration.

        ``mode`` is ``LOADS`` (tip moment ``M_tip`` [N m] given) or ``POSE`` (tip position
        ``r_t`` [m] and rotation ``C_t`` given), :func:`bearingless.flexbeam.kernel.assemble`.
        """
        n = 9 * self.S - (6 if mode == kernel.LOADS else 3)
        R, J = np.empty(n), np.empty((n, n))
        kernel.assemble(
            self.sn, self.Rs, self.Cs, self.Ms, self.yend, self.Yend, mode, M_tip, r_t, C_t,
            self.g.length, self.g.cm, R, J,
        )  # fmt: skip
        return R, J

    def system_at_tip(self) -> tuple[Array, Array]:
        """Return the ``POSE`` system about the tip pose the last integration reached.

        Its tip residual is zero and its tip rows are the derivatives of the tip pose to
        the unknowns.
        """
        tip = self.tip_state
        return self.system(kernel.POSE, tip[12:15], tip[0:3].copy(), tip[3:12].reshape(3, 3).copy())

    def evaluate(
        self, mode: int, M_tip: Array, r_t: Array, C_t: Array, moments: bool, forces: bool
    ) -> tuple[Array, Array]:
        """Integrate the segments and return the scaled residual and Jacobian."""
        self.integrate(moments, forces)
        return self.system(mode, M_tip, r_t, C_t)

    def step(self, dx: Array, mode: int) -> None:
        """Add a scaled Newton step to the unknowns."""
        g = self.g
        kernel.apply_step(dx, self.S, mode, self.Rs, self.Cs, self.Ms, self.F, g.length, g.cm)

    def newton(
        self,
        mode: int,
        M_tip: Array,
        r_t: Array,
        C_t: Array,
        tol: float,
        max_iter: int,
        norm0: float = np.inf,
    ) -> tuple[int, float, int, Array]:
        """Solve the shooting equations by Newton from the current unknowns.

        Returns ``(iterations, residual, status, K)``, ``K`` the exact tip stiffness
        (NaN unless converged); ``norm0`` as :meth:`damped_newton`.
        """

        def evaluate() -> tuple[Array, Array]:
            return self.evaluate(mode, M_tip, r_t, C_t, True, mode == kernel.POSE)

        iters, res, status = self.damped_newton(evaluate, mode, tol, max_iter, norm0)
        if status == CONVERGED:
            return iters, res, status, self.stiffness(mode)
        return iters, res, status, np.full((6, 6), np.nan)

    def damped_newton(
        self,
        evaluate: Callable[[], tuple[Array, Array]],
        mode: int,
        tol: float,
        max_iter: int,
        norm0: float = np.inf,
    ) -> tuple[int, float, int]:
        """Run Newton on ``evaluate() -> (scaled residual, Jacobian)`` of these unknowns.

        A step that increases the residual 2-norm is halved (at most 10 times in a
        row); a singular Jacobian or a non-finite residual ends the iteration, and so
        does a start whose squared residual norm is not below ``norm0`` (the start was
        a step from a state with that norm). Returns ``(iterations, residual, status)``.
        """
        saved = (self.Rs.copy(), self.Cs.copy(), self.Ms.copy(), self.F.copy())
        step: Array = np.zeros(0)
        norm_old, halvings, iters = norm0, 0, 0
        while True:
            R, J = evaluate()
            with np.errstate(over="ignore", invalid="ignore"):  # a diverged iterate
                norm = float(R @ R)
            res = float(np.max(np.abs(R))) if np.isfinite(norm) else np.inf
            if res <= tol:
                return iters, res, CONVERGED
            if iters >= max_iter:
                return iters, res, MAX_ITER
            if not norm < norm_old:  # the step made things worse: backtrack along it
                if step.size == 0:  # no step of ours to backtrack: a bad start
                    return iters, res, DIVERGED
                iters += 1
                halvings += 1
                if halvings > 10:
                    return iters, res, DIVERGED
                step *= 0.5
                self.Rs[:], self.Cs[:], self.Ms[:], self.F[:] = saved
                self.step(step, mode)
                continue
            iters += 1
            halvings, norm_old = 0, norm
            try:
                step = np.asarray(np.linalg.solve(J, -R), dtype=float)
            except np.linalg.LinAlgError:  # a singular Jacobian (a bifurcation point)
                return iters, res, DIVERGED
            for a, b in zip(saved, (self.Rs, self.Cs, self.Ms, self.F), strict=True):
                a[:] = b
            self.step(step, mode)

    def chord(
        self,
        inverse_jacobian: Array,
        r_t: Array,
        C_t: Array,
        tol: float,
        max_iter: int,
        delta: float,
        norm0: float,
        expected: float,
    ) -> tuple[int, float, int, Array]:
        r"""Solve the one-segment ``POSE`` system by chord steps from a predicted start.

        The start is a Newton step of size ``delta`` (the scaled pose change [-]) from
        a converged neighbour: ``inverse_jacobian`` (6, 6) is the neighbour's, the
        squared norm of its scaled residual at the new pose is ``norm0`` and the
        residual expected at the start is ``expected`` [-]. The chord steps use that
        Jacobian, so the state is integrated without sensitivities (a quarter of the
        cost); the residual contracts linearly, at first by about ``res / delta`` (the
        Jacobian is off by ``O(delta)``), then at the slowest rate observed. When the
        residual is predicted to meet ``tol``, the sensitivities are integrated too; from such an
        evaluation on the steps are exact Newton steps, and the converged state's give
        ``K``; so are they after a chord step that reduced the residual by less than
        :data:`CHORD_CONTRACTION`. A step that does not reduce the residual norm, or a
        start no better than the neighbour, ends the iteration (the caller then runs
        :meth:`newton`). Returns as :meth:`newton`.
        """
        g = self.g
        R = np.empty(6)
        full = expected <= tol
        iters, res_old, norm_old, rate = 0, np.inf, norm0, 0.0
        while True:
            self.integrate(full, full)
            res = kernel.tip_residual(self.tip_state, r_t, C_t, g.length, R)
            if res <= tol:
                if not full:  # the same state again, with its sensitivities for K
                    self.integrate(True, True)
                return iters, res, CONVERGED, self.stiffness(kernel.POSE)
            norm = float(R @ R) if res < np.inf else np.inf
            if iters >= max_iter:
                return iters, res, MAX_ITER, _NAN_STIFFNESS
            if not norm < norm_old:
                return iters, res, DIVERGED, _NAN_STIFFNESS
            if not (full or res < CHORD_CONTRACTION * res_old):
                full = True  # the chord stalls: Newton from here, with this state's Jacobian
                self.integrate(True, True)
            iters += 1
            if full:
                _, J = self.system(kernel.POSE, NO_POSE[0], r_t, C_t)
                try:
                    inverse_jacobian = np.asarray(np.linalg.inv(J), dtype=float)
                except np.linalg.LinAlgError:
                    return iters, res, DIVERGED, _NAN_STIFFNESS
            # the contraction is linear but uneven: predict with the slowest seen so far
            rate = max(rate, res / res_old if res_old < np.inf else res / max(delta, res))
            full = full or rate * res <= tol
            res_old, norm_old = res, norm
            self.step(-(inverse_jacobian @ R), kernel.POSE)

    def stiffness(self, mode: int) -> Array:
        r"""Return the exact tip stiffness ``K = d(F, M)/d(u, phi)`` at a converged state.

        ``mode`` is the mode the state was just converged in (after ``LOADS`` only the
        force sensitivities are integrated; the others are the converged evaluation's).
        Implicit function theorem on the ``POSE`` system with the target at the current
        tip pose: :math:`J\,dx = -\partial R/\partial(u_t, \phi_t)`; ``dF`` is the force
        part of ``dx`` and ``dM = dm_end``.
        """
        g, S = self.g, self.S
        if mode == kernel.LOADS:
            self.integrate(False, True)
        _, J = self.system_at_tip()
        X = np.asarray(np.linalg.solve(J, _pose_rhs(S, g.length)), dtype=float)
        K = np.empty((6, 6))
        # dF from the force unknowns; dM = dm_end through the last segment's rotation,
        # moment and force unknowns
        kernel.stiffness_rows(X, self.Yend[-1], S, g.length, g.cm, K)
        return K

    def solution(
        self,
        M_tip: Array,
        K: Array,
        iters: int,
        res: float,
        steps: int,
        where: str | Callable[[], str],
    ) -> FlexbeamSolution:
        """Return the solution; raise if the stretch ``1 + N/EA`` is not positive.

        ``where`` (or its value, built only for the message) names the case.
        """
        g = self.g
        F, ys = self.F.copy(), self.ys.copy()  # the shape fields are views of ys
        stretch = 1.0 + (ys[:, 3:12:3] @ F) / g.ea_nodes  # the tangent C e1 . F / EA
        if not stretch.min() > 0.0:
            raise ConvergenceError(
                f"flexbeam equilibrium converged in {iters} iterations at "
                f"{where if isinstance(where, str) else where()} (residual {res:.1e}) to a "
                f"state with axial stretch 1 + N/EA = {np.min(stretch):.3g} <= 0: "
                "compression beyond EA, no physical equilibrium"
            )
        tip = ys[-1]
        fields = {
            "tip_force": F,
            "tip_moment": np.array(M_tip, dtype=float),
            "tip_displacement": tip[0:3] - g.tip0,
            "tip_rotation": tip[3:12].reshape(3, 3) @ g.C0.T,
            "root_force": -F,
            "root_moment": -self.Ms[0],
            "positions": ys[:, 0:3],
            "rotations": ys[:, 3:12].reshape(-1, 3, 3),
            "internal_moments": ys[:, 12:15],
            "stiffness": np.array(K, dtype=float),
        }
        for a in (ys, *fields.values()):
            a.setflags(write=False)
        return FlexbeamSolution._frozen(
            stations=g.nodes, iterations=int(iters), residual=float(res), steps=int(steps),
            **fields,
        )  # fmt: skip


#: Continuation increments: first fraction, smallest fraction before giving up.
FIRST_INCREMENT, MIN_INCREMENT = 0.25, 1.0 / 1024.0


def continuation(
    attempt: Callable[[float, float], tuple[int, float, int]],
    accept: Callable[[float], None],
    budget: int,
) -> tuple[bool, int, float, float]:
    """Follow a path from fraction 0 to 1 with adaptive increments.

    ``attempt(done, target)`` runs one Newton solve at the fraction ``target`` from the
    state accepted at ``done``; ``accept(target)`` keeps its result. Returns ``(ok,
    iterations, residual, fraction reached)``.
    """
    done, dlam, total, res = 0.0, FIRST_INCREMENT, 0, np.inf
    while done < 1.0:
        target = min(1.0, done + dlam)
        iters, res, status = attempt(done, target)
        total += iters
        if status == CONVERGED:
            accept(target)
            done = target
            if iters <= 4:
                dlam *= 2.0
        else:
            dlam *= 0.5
            if dlam < MIN_INCREMENT or total > budget:
                return False, total, res, done
    return True, total, res, done
