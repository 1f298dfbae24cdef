"""Benchmark: flexbeam equilibrium plus tip stiffness, exact method vs the [H79] scheme.

Run from the repository root (one core, BLAS single-threaded)::

    taskset -c 0 .venv/bin/python bench/bench_flexbeam.py [pose | steps]

(``pose``: only the warm pose solves; ``steps``: only the accuracy of 8/16/32 steps for
the presets' flexbeams; ``PYTHONPATH=<another checkout>/src`` times another version.)

The typical loaded case: the flexbeam of the nominal configuration (l = 0.5 m, EA = 2e8
N, EI_flap = 2e4, EI_lag = 4e5, GJ = 1.5e3 N m^2) under a blade's centrifugal force
(m = 30 kg at 2.5 m, 44.4 rad/s: 1.5e5 N) and flap and lag moments of 1e3 N m.
Accuracy is the tip-displacement error against a converged reference (RK8 with 512
steps, tol 1e-13), relative to |u_ref|; the stiffness error is per entry, scaled by
sqrt(K_ii K_jj). Times are the best of five repeats of the mean of many calls, in CPU
time of the process (the same as wall time on a quiet core, and less disturbed by other
processes on a shared one).
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import functools  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402

import numpy as np  # noqa: E402
from scipy.optimize import least_squares  # noqa: E402

from bearingless.flexbeam import (  # noqa: E402
    FlexbeamProperties,
    FlexbeamSolution,
    kernel,
    perturbation_scales,
    shooting,
    solve_tip_loads,
    solve_tip_loads_paper,
    solve_tip_pose,
    tip_stiffness,
    tip_stiffness_perturbation,
)
from bearingless.flexbeam.grid import grid  # noqa: E402
from bearingless.frames import (  # noqa: E402
    angles_from_rotation,
    rotation_from_angles,
    rotation_from_vector,
    vector_from_rotation,
)

PROPS = FlexbeamProperties.uniform(0.5, 2e8, 2e4, 4e5, 1.5e3)
FORCE = np.array([30.0 * 2.5 * 44.4**2, 0.0, 0.0])  # 1.48e5 N
MOMENT = np.array([0.0, -1e3, 1e3])  # flap up, lead
#: The flexbeam tolerance of the blade equilibrium (equilibrium.solve_equilibrium:
#: 0.1 tol F0 / EA with tol = 1e-10 and F0 the centrifugal force): 7.4e-15.
TOL_EQUILIBRIUM = 0.1 * 1e-10 * FORCE[0] / PROPS.axial_stiffness


def best_time(fn: Callable[[], object], seconds: float = 0.4) -> float:
    """Return the best of five means [s] of ``fn()``, each repeat about ``seconds``/5."""
    fn()
    t = time.process_time()
    fn()
    once = max(time.process_time() - t, 1e-6)
    n = max(1, int(seconds / 5 / once))
    best = np.inf
    for _ in range(5):
        t = time.process_time()
        for _ in range(n):
            fn()
        best = min(best, (time.process_time() - t) / n)
    return best


def integrations(fn: Callable[[], object]) -> tuple[int, int]:
    """Return the integrations ``fn()`` makes: (with sensitivities, state only)."""
    count = [0, 0]
    integrate, warm = kernel.integrate_segments, kernel.warm_pose

    def counted(*args: object) -> None:
        count[0 if args[9] or args[10] else 1] += 1  # moment_dirs, force_dirs
        integrate(*args)  # type: ignore[arg-type]

    def counted_warm(*args: object) -> tuple[int, int, float, float, int, int]:
        found = warm(*args)  # type: ignore[arg-type]
        count[0] += found[4]  # the compiled warm solve counts its own integrations
        count[1] += found[5]
        return found

    kernel.integrate_segments = counted  # type: ignore[assignment]
    kernel.warm_pose = counted_warm  # type: ignore[assignment]
    try:
        fn()
    finally:
        kernel.integrate_segments, kernel.warm_pose = integrate, warm
    return count[0], count[1]


def warm_pose() -> None:
    """Print the cost of solve_tip_pose from a neighbouring solution (the equilibrium's call).

    The neighbour is the typical case; the pose moves by ``rel`` of itself (displacement
    times ``1 + rel``, rotation vector times ``1 + rel``), as one Newton step of the
    blade equilibrium moves it near convergence. Tolerances: the default 1e-10 and the
    equilibrium's (neighbour converged to the same).
    """
    print("solve_tip_pose from a neighbouring solution (pose times 1 + rel), with K:")
    print(f"  {'rel':>6} {'tol':>8} {'ms/call':>8} {'iterations':>10} {'integrations':>22}")
    for tol in (1e-10, TOL_EQUILIBRIUM):
        base = solve_tip_loads(PROPS, FORCE, MOMENT, tol=tol)
        phi = vector_from_rotation(base.tip_rotation)
        for rel in (1e-3, 1e-4, 1e-5, 1e-6):
            u = base.tip_displacement * (1.0 + rel)
            C = rotation_from_vector(phi * (1.0 + rel))
            solve = functools.partial(solve_tip_pose, PROPS, u, C, guess=base, tol=tol)
            t, sol, (full, state) = best_time(solve), solve(), integrations(solve)
            print(f"  {rel:6.0e} {tol:8.1e} {1e3 * t:8.3f} {sol.iterations:10d} "
                  f"{f'{full} with K, {state} state only':>22}")  # fmt: skip
    print()


def steps_for_presets() -> None:
    """Print the error of 8, 16 and 32 steps at each preset's equilibrium.

    Under the tip loads of the preset's blade equilibrium, against 512 steps (tol 1e-14):
    the tip displacement relative to ``|u|``, the tip rotation [rad], the stiffness per
    entry scaled by ``sqrt(K_ii K_jj)``; and the cost of the equilibrium's call with
    that many steps, a pose solve from a neighbour (``u`` times ``1 + 1e-5``, its
    flexbeam tolerance).
    """
    from bearingless.config import load_config
    from bearingless.hub_fixed import RotorModel, solve_equilibrium

    print("steps: errors at the presets' equilibrium loads against 512 steps")
    print(f"  {'preset':<12} {'steps':>5} {'u error':>9} {'phi [rad]':>9} {'K error':>9} "
          f"{'ms warm pose':>12}")  # fmt: skip
    seen: set[bytes] = set()
    for name in ("nominal", "case-II", "case-III-L", "case-III-T", "case-IV-L", "case-IV-T"):
        rotor = RotorModel.from_config(load_config(name))
        eq = solve_equilibrium(rotor)
        props, F, M = rotor.flexbeam, eq.flexbeam.tip_force, eq.flexbeam.tip_moment
        if (key := np.r_[F, M].round(6).tobytes()) in seen:
            continue
        seen.add(key)
        ref = solve_tip_loads(props, F, M, steps=512, tol=1e-14)
        K_ref = tip_stiffness(ref)
        d = np.sqrt(np.abs(np.diag(K_ref)))
        tol = 0.1 * 1e-10 * float(np.linalg.norm(F)) / props.axial_stiffness
        for steps in (8, 16, 32):
            sol = solve_tip_loads(props, F, M, steps=steps, tol=1e-14)
            e_u = np.max(np.abs(sol.tip_displacement - ref.tip_displacement))
            e_u /= np.linalg.norm(ref.tip_displacement)
            e_phi = np.max(np.abs(vector_from_rotation(sol.tip_rotation @ ref.tip_rotation.T)))
            e_K = np.max(np.abs(tip_stiffness(sol) - K_ref) / np.outer(d, d))
            u, C = sol.tip_displacement * (1.0 + 1e-5), sol.tip_rotation
            near = functools.partial(solve_tip_pose, props, u, C, guess=sol, steps=steps, tol=tol)
            t = best_time(near)
            print(f"  {name:<12} {steps:5d} {e_u:9.1e} {e_phi:9.1e} {e_K:9.1e} {1e3 * t:12.3f}")
    print()


def errors(sol: FlexbeamSolution, K: np.ndarray, ref: FlexbeamSolution) -> tuple[float, float]:
    K_ref = tip_stiffness(ref)
    d = np.sqrt(np.abs(np.diag(K_ref)))
    e_u = np.max(np.abs(sol.tip_displacement - ref.tip_displacement))
    e_u /= np.linalg.norm(ref.tip_displacement)
    return float(e_u), float(np.max(np.abs(K - K_ref) / np.outer(d, d)))


def exact(steps: int, tol: float) -> tuple[FlexbeamSolution, np.ndarray]:
    sol = solve_tip_loads(PROPS, FORCE, MOMENT, steps=steps, tol=tol)
    return sol, tip_stiffness(sol)


def paper(rtol: float, eps: float) -> tuple[FlexbeamSolution, np.ndarray]:
    tol = max(1e-12, 10.0 * rtol)
    sol = solve_tip_loads_paper(PROPS, FORCE, MOMENT, rtol=rtol, tol=tol)
    resolve = functools.partial(solve_tip_loads_paper, rtol=rtol, tol=tol)
    return sol, tip_stiffness_perturbation(PROPS, sol, eps, solve=resolve)


def paper_compiled(steps: int, eps: float) -> tuple[np.ndarray, np.ndarray]:
    """Run the [H79] scheme (LM on Eq. (3), six perturbed solves) on the compiled RK8.

    Separates the algorithm from the implementation: the same RK8 kernel as the exact
    method, without sensitivities, inside Levenberg-Marquardt.
    """
    g = grid(PROPS, steps)
    A, b, c = kernel.RK8
    n = g.nodes.size - 1
    tip0 = g.length * g.C0[:, 0]
    Y, P, ys = np.zeros((0, 15)), np.zeros((3, 0)), np.empty((n + 1, 15))

    def deflections(F: np.ndarray, M: np.ndarray, q0: np.ndarray) -> np.ndarray:
        def mismatch(q: np.ndarray) -> np.ndarray:
            y = np.r_[np.zeros(3), g.C0.ravel(), M + np.cross(tip0 + g.length * q[0:3], F)]
            kernel.integrate(g.nodes, g.seg, g.st, g.tab, A, b, c, 0, n, y, F, Y, P, ys)
            C = y[3:12].reshape(3, 3) @ g.C0.T
            return np.r_[(y[0:3] - tip0) / g.length, angles_from_rotation(C)] - q

        fit = least_squares(mismatch, q0, method="lm", xtol=1e-12, ftol=1e-12, gtol=1e-15)
        return np.asarray(fit.x)

    q = deflections(FORCE, MOMENT, np.zeros(6))
    force_unit, moment_unit = perturbation_scales(PROPS)
    flex = np.empty((6, 6))
    for j in range(6):
        d = np.zeros(6)
        d[j] = eps * (force_unit if j < 3 else moment_unit)
        qj = deflections(FORCE + d[0:3], MOMENT + d[3:6], q)
        C, Cj = rotation_from_angles(*q[3:6]), rotation_from_angles(*qj[3:6])
        rot = vector_from_rotation(Cj @ C.T)
        flex[:, j] = np.r_[(qj[0:3] - q[0:3]) * g.length, rot] / d[j]
    return q, np.linalg.inv(flex)


def jit_times() -> str:
    """Return the first-call times with an empty and with a filled numba cache.

    The calls: one dead-load solve, one cold and one warm pose solve.
    """
    code = (
        "import time; t = time.perf_counter(); import numpy as np; "
        "from bearingless.flexbeam import FlexbeamProperties, solve_tip_loads, solve_tip_pose; "
        "p = FlexbeamProperties.uniform(0.5, 2e8, 2e4, 4e5, 1.5e3); "
        "s = solve_tip_loads(p, [1.5e5, 0, 0], [0, -1e3, 1e3]); "
        "solve_tip_pose(p, s.tip_displacement, s.tip_rotation); "
        "solve_tip_pose(p, s.tip_displacement * 1.001, s.tip_rotation, guess=s); "
        "print(f'{time.perf_counter() - t:.1f}')"
    )
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        cold, warm = (
            subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                           text=True, check=True).stdout.strip()
            for _ in range(2)
        )  # fmt: skip
    return f"import + first solves: {cold} s with an empty numba cache, {warm} s cached"


def integrator_choice() -> None:
    """Print error and cost of RK4, RK6 and RK8 on two hard cases (the choice of TABLEAU)."""
    cases = {
        "elastica P l^2/EI = 2": (
            FlexbeamProperties.uniform(1.0, 1e12, 1.0, 1.0, 1.0),
            [0.0, 0.0, 2.0],
            [0.0] * 3,
        ),
        "3-D, 0.55 rad": (
            FlexbeamProperties.uniform(1.0, 1e3, 1.0, 3.0, 0.5, 0.05, 0.02, 0.1),
            [2.0, 0.6, -1.0],
            [0.4, -0.8, 1.1],
        ),
    }
    print("integrator choice: tip-displacement error / l and ms per solve + K")
    saved = shooting.TABLEAU
    try:
        for name in ("RK4", "RK6", "RK8"):
            shooting.TABLEAU = getattr(kernel, name)
            for case, (props, F, M) in cases.items():
                ref = solve_tip_loads(props, F, M, steps=1024, tol=1e-13)
                cells = []
                for steps in (8, 16, 32, 64):
                    sol = solve_tip_loads(props, F, M, steps=steps, tol=1e-13)
                    err = np.max(np.abs(sol.tip_displacement - ref.tip_displacement))
                    t = best_time(
                        lambda p=props, f=F, m=M, n=steps: solve_tip_loads(p, f, m, steps=n)
                    )
                    cells.append(f"{steps:3d}: {err:7.1e} {1e3 * t:5.2f}")
                print(f"  {name} {case:<22} " + "  ".join(cells))
    finally:
        shooting.TABLEAU = saved
    print()


def main() -> None:
    ref = solve_tip_loads(PROPS, FORCE, MOMENT, steps=512, tol=1e-13)
    print(f"typical case: F = {FORCE.round(0)} N, M = {MOMENT} N m, |u| = "
          f"{np.linalg.norm(ref.tip_displacement):.3e} m")  # fmt: skip
    print()
    print(f"{'method':<46} {'setting':>12} {'u error':>9} {'K error':>9} {'ms/call':>9}")
    rows = []
    for steps, tol in ((4, 1e-8), (4, 1e-10), (8, 1e-12), (32, 1e-10), (32, 1e-12)):
        sol, K = exact(steps, tol)
        t = best_time(lambda s=steps, r=tol: exact(s, r))
        e_u, e_K = errors(sol, K, ref)
        rows.append(("exact: RK8 shooting + exact K", f"{steps} st {tol:.0e}", e_u, e_K, t))
        print(f"{rows[-1][0]:<46} {rows[-1][1]:>12} {e_u:9.1e} {e_K:9.1e} {1e3 * t:9.3f}")
    for rtol in (1e-6, 1e-8, 1e-10, 1e-12):
        eps = 1e-6 if rtol < 1e-9 else 1e-4
        sol, K = paper(rtol, eps)
        t = best_time(lambda r=rtol, e=eps: paper(r, e), seconds=2.0)
        e_u, e_K = errors(sol, K, ref)
        rows.append(("[H79]: DOP853 + LM + Eq. (5)", f"rtol {rtol:.0e}", e_u, e_K, t))
        print(f"{rows[-1][0] + f' (eps {eps:.0e})':<46} {f'rtol {rtol:.0e}':>12} "
              f"{e_u:9.1e} {e_K:9.1e} {1e3 * t:9.3f}")  # fmt: skip
    q, K = paper_compiled(32, 1e-6)
    t = best_time(lambda: paper_compiled(32, 1e-6), seconds=1.0)
    u = q[0:3] * PROPS.length
    e_u = np.max(np.abs(u - ref.tip_displacement)) / np.linalg.norm(ref.tip_displacement)
    d = np.sqrt(np.abs(np.diag(tip_stiffness(ref))))
    e_K = np.max(np.abs(K - tip_stiffness(ref)) / np.outer(d, d))
    print(f"{'[H79] algorithm on the compiled RK8 (eps 1e-6)':<46} {'32 steps':>12} "
          f"{e_u:9.1e} {e_K:9.1e} {1e3 * t:9.3f}")  # fmt: skip
    print()
    # equal accuracy: for each paper setting, the cheapest exact setting at least as
    # accurate in the tip displacement
    print("equal tip-displacement accuracy (exact: the fastest setting at least as accurate):")
    exact_rows = [r for r in rows if r[0].startswith("exact")]
    for p in (r for r in rows if r[0].startswith("[H79]")):
        match = [r for r in exact_rows if r[2] <= max(p[2], 1e-15)]
        if not match:
            continue
        e = min(match, key=lambda r: r[4])
        print(f"  [H79] {p[1]} (u error {p[2]:.1e}, {1e3 * p[4]:.1f} ms) vs exact {e[1]} "
              f"(u error {e[2]:.1e}, {1e3 * e[4]:.3f} ms): {p[4] / e[4]:.0f}x")  # fmt: skip
    print()
    warm_pose()
    print(jit_times())
    print()
    integrator_choice()
    steps_for_presets()


if __name__ == "__main__":
    {"pose": warm_pose, "steps": steps_for_presets}.get(sys.argv[-1], main)()
