"""Benchmark: forward flight (issue #17, "Must show"; docs/performance.md, "Forward flight").

Targets: a hub-fixed forward-flight point (trim, periodic equilibrium, Floquet) under
50 ms warm; a coupled air-resonance point in forward flight under 1 s; a 21-point
advance-ratio sweep of air-resonance-IIA from 0 to 0.4 under 30 s on two cores. Run:

    taskset -c 1 python bench/bench_forward_flight.py [--repeat N] [--cold]
    taskset -c 1 python bench/bench_forward_flight.py --breakdown [--repeat N]
    taskset -c 0,1 python bench/bench_forward_flight.py --sweep [--jobs 2]

The points: nominal, case-II and case-IV-T hub fixed at mu = 0.2, air-resonance-IIA at
mu = 0.15, each through :func:`bearingless.analyze` (the CLI's ``analyze``). "warm" is
the best of ``N`` (default 5) repeated calls in one process, the compiled kernels
loaded (the best is the one to read on a loaded machine: other processes only ever add
time); "warm start" the same from the result at mu - 0.02 as ``guess`` (what a sweep
passes). ``--cold`` also times, in fresh processes, the first point (import, kernels
from the numba cache, solve). ``--breakdown`` wraps the stages in timers and prints,
for the best of the repeats of each point, the time in each stage (a stage inside
another is counted in both; "blade loads" holds the linearization's batch too).
``--sweep`` times the 21-point sweep of air-resonance-IIA over ``flight.advance_ratio``
0..0.4 through :func:`bearingless.sweep.sweep` with ``jobs`` processes (default 2; pin to two cores
with ``taskset -c 0,1``, or to one with ``-c 1`` and ``--jobs 1``).
"""

from __future__ import annotations

import collections
import functools
import subprocess
import sys
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from bearingless.analysis import analyze
from bearingless.config import load_config, replace_key

POINTS = [
    ("nominal", 0.2),
    ("case-II", 0.2),
    ("case-IV-T", 0.2),
    ("air-resonance-IIA", 0.15),
]

_COLD = """
import time
t0 = time.perf_counter()
from bearingless.analysis import analyze
from bearingless.config import load_config
analyze(load_config({name!r}, ["flight.advance_ratio={mu}"]))
print(time.perf_counter() - t0)
"""


def best_seconds(fn: Callable[[], object], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def configured(name: str, mu: float) -> Any:
    return load_config(name, [f"flight.advance_ratio={mu}"])


def points(repeat: int, cold: bool) -> None:
    """Print the warm, warm-started and (optionally) cold time of each point [ms]."""
    head = f"{'point':<26} {'warm [ms]':>10} {'warm start [ms]':>16}"
    print(head + (f" {'cold, new process [ms]':>23}" if cold else ""))
    for name, mu in POINTS:
        cfg = configured(name, mu)
        neighbour = analyze(configured(name, mu - 0.02))
        analyze(cfg)
        warm = best_seconds(lambda c=cfg: analyze(c), repeat)
        started = best_seconds(lambda c=cfg, g=neighbour: analyze(c, guess=g), repeat)
        line = f"{name + f' mu={mu:g}':<26} {1e3 * warm:>10.1f} {1e3 * started:>16.1f}"
        if cold:
            out = subprocess.run(
                [sys.executable, "-c", _COLD.format(name=name, mu=mu)],
                capture_output=True,
                text=True,
                check=True,
            )
            line += f" {1e3 * float(out.stdout.split()[-1]):>23.0f}"
        print(line)


def breakdown(repeat: int) -> None:
    """Print the time of each stage of the best repeat of each point [ms].

    The stages are module functions replaced by timed wrappers where their callers look
    them up (about 1 us per call added).
    """
    import bearingless.analysis as analysis
    import bearingless.coupled.forward_flight as coupled_ff
    import bearingless.hub_fixed.periodic as periodic
    import bearingless.linear.hill as hill

    spent: dict[str, float] = collections.defaultdict(float)
    calls: dict[str, int] = collections.defaultdict(int)

    def timed(module: object, name: str, label: str) -> None:
        fn = getattr(module, name)

        @functools.wraps(fn)
        def wrapper(*args: object, **kwargs: object) -> object:
            t0 = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                spent[label] += time.perf_counter() - t0
                calls[label] += 1

        setattr(module, name, wrapper)

    stages = [
        (coupled_ff, "solve_air_resonance_trim", "thrust trim (coupled)"),
        (analysis, "solve_periodic_equilibrium", "periodic equilibrium (hub fixed)"),
        (coupled_ff, "solve_periodic_equilibrium", "  periodic solves of the trim"),
        (periodic, "_newton", "  Newton at one truncation H"),
        (periodic, "_residual", "    residual evaluations"),
        (periodic, "solve_tip_pose", "      flexbeam pose solves"),
        (periodic, "blade_loads", "      blade loads (compiled)"),
        (periodic, "_jacobian", "    Jacobian assembly"),
        (analysis, "forward_flight_modes", "Floquet modes (hub fixed)"),
        (periodic.PeriodicLinearization, "at_hill_azimuths", "  linearization at 64 azimuths"),
        (coupled_ff, "_mean_torque", "mean torque (coupled)"),
        (coupled_ff, "orbit_rotating_frame_systems", "rotating-frame blocks (coupled)"),
        (coupled_ff, "_blade_blocks", "  blade blocks (both)"),
        (coupled_ff, "to_fixed_frame", "multiblade transform (coupled)"),
        (hill, "_hill_representatives", "Hill whole eigenproblems"),
        (hill.np.linalg, "eig", "  LAPACK eig"),
        (hill, "_refined_representatives", "Hill refined representatives"),
        (hill, "_hill_pencil", "Hill matrices"),
        (analysis, "blade_loading", "blade loading (stall check)"),
    ]
    for module, name, label in stages:
        timed(module, name, label)
    for name, mu in POINTS:
        cfg = configured(name, mu)
        analyze(cfg)
        best: tuple[float, dict[str, float], dict[str, int]] = (np.inf, {}, {})
        for _ in range(repeat):
            spent.clear()
            calls.clear()
            t0 = time.perf_counter()
            analyze(cfg)
            total = time.perf_counter() - t0
            if total < best[0]:
                best = (total, dict(spent), dict(calls))
        total, parts, counts = best
        print(f"{name}, mu = {mu:g}, best of {repeat}: ms (calls)")
        print(f"  {'analyze':<38} {1e3 * total:8.2f}")
        for _, _, label in stages:
            if label in parts:
                print(f"  {label:<38} {1e3 * parts[label]:8.2f} ({counts[label]})")


def sweep_time(jobs: int, repeat: int) -> None:
    """Print the time of the 21-point advance-ratio sweep of air-resonance-IIA [s]."""
    from bearingless.sweep import sweep

    cfg = load_config("air-resonance-IIA")
    values = np.linspace(0.0, 0.4, 21)
    analyze(replace_key(cfg, "flight.advance_ratio", 0.1))  # this process's kernels loaded
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = sweep(cfg, {"flight.advance_ratio": values}, jobs=jobs)
        best = min(best, time.perf_counter() - t0)
    failed = [f"mu = {v['flight.advance_ratio']:g}: {e}" for _, v, e in result.failures]
    print(
        f"air-resonance-IIA, flight.advance_ratio = 0..0.4 (21 points), jobs = {jobs}, "
        f"best of {repeat}: {best:.1f} s ({best / values.size:.2f} s per point)"
        + (f"; failed points: {failed}" if failed else "")
    )


def option(args: list[str], name: str, default: int) -> int:
    if name in args:
        return int(args[args.index(name) + 1])
    return default


if __name__ == "__main__":
    argv = sys.argv[1:]
    if "--breakdown" in argv:
        breakdown(option(argv, "--repeat", 5))
    elif "--sweep" in argv:
        sweep_time(option(argv, "--jobs", 2), option(argv, "--repeat", 1))
    else:
        points(option(argv, "--repeat", 5), "--cold" in argv)
