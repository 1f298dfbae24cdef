"""Benchmark: one hub-fixed point (equilibrium + linearization + eigenvalues).

Targets (docs/performance.md, "Hub-fixed point"): under 5 ms from cold (no starting
guess) and under 2 ms warm-started from a neighbouring point (theta_0.75 + 0.005 rad:
the guess's tangent predicts the new equilibrium). Run:

    taskset -c 0 python bench/bench_hub_fixed.py [PRESET ...] [--airloads] [--compile]
    taskset -c 0 python bench/bench_hub_fixed.py --breakdown [PRESET] [--repeat N]

Prints, per preset, the median and the best of repeated runs in milliseconds (the best
is the one to read on a loaded machine: other processes only ever add time), and the
Newton iterations. ``--airloads`` times instead each preset with ``aero.airloads =
"lift"`` and with the default ``"greenberg"``, alternated in the same run, and prints the
ratio of the best times (target: at most 1.2, docs/performance.md). ``--compile`` also
times, in fresh processes with an empty numba cache, the first hub-fixed point (import,
compilation, solve) and the compilation of the blade-load kernel alone. ``--breakdown``
times a warm 241-point sweep of ``analysis.pitch`` 0..0.3 through the API
(:func:`bearingless.sweep.sweep`, one process) and the stages of its points, each
wrapped in a timer (docs/performance.md, "Hub-fixed sweep point"): milliseconds per
point of the repeat with the least total (default 5 repeats).
"""

from __future__ import annotations

import collections
import functools
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

from bearingless.analysis import hub_fixed_modes
from bearingless.config import load_config
from bearingless.hub_fixed import RotorModel, Target, linearize_hub_fixed, solve_equilibrium


def point(rotor: RotorModel, target: Target, guess=None):
    eq = solve_equilibrium(rotor, target, guess=guess)
    return eq, hub_fixed_modes(rotor, linearize_hub_fixed(rotor, eq), eq)


def timings_ms(fn, repeat: int = 50) -> tuple[float, float]:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * statistics.median(times), 1e3 * min(times)


# Run in a fresh interpreter: the first point, then the blade kernel's compilation
# alone (the flexbeam kernels and numba's own start-up already paid by the first part).
_FIRST_POINT = """
import time
t0 = time.perf_counter()
from bearingless.analysis import analyze
from bearingless.config import load_config
analyze(load_config("nominal"))
print(time.perf_counter() - t0)
"""
_KERNEL_ONLY = """
import time
import numpy as np
from bearingless.config import load_config
from bearingless.hub_fixed import RotorModel, blade_loads
from bearingless.flexbeam import solve_tip_loads
rotor = RotorModel.from_config(load_config("nominal"))
solve_tip_loads(rotor.flexbeam, np.zeros(3), np.zeros(3))
z = np.zeros((1, 6), dtype=complex)
t0 = time.perf_counter()
blade_loads(rotor, z, z, z, 0.0, 0.0)
print(time.perf_counter() - t0)
"""


def compile_seconds(script: str) -> float:
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        out = subprocess.run(
            [sys.executable, "-c", script], env=env, capture_output=True, text=True, check=True
        )
    return float(out.stdout.strip().splitlines()[-1])


def compare_airloads(presets: list[str], rounds: int = 5) -> None:
    """Print the best cold and warm times with "lift" and "greenberg", and their ratios."""
    print(
        f"{'preset':<22} {'cold lift/greenberg [ms]':>25} {'ratio':>6} "
        f"{'warm lift/greenberg [ms]':>25} {'ratio':>6}"
    )
    for name in presets:
        runs = {}
        for model in ("lift", "greenberg"):
            cfg = load_config(name, [f"aero.airloads={model}"])
            rotor = RotorModel.from_config(cfg)
            theta = cfg.analysis.pitch
            eq0, _ = point(rotor, Target.pitch(theta))
            runs[model] = (rotor, theta, eq0)
        best: dict[str, list[float]] = {m: [np.inf, np.inf] for m in runs}
        for _ in range(rounds):  # alternated, so that a slow spell hits both alike
            for model, (rotor, theta, eq0) in runs.items():
                cold = timings_ms(lambda r=rotor, t=theta: point(r, Target.pitch(t)), 20)[1]
                warm = timings_ms(
                    lambda r=rotor, t=theta, g=eq0: point(r, Target.pitch(t + 0.005), g), 20
                )[1]
                best[model] = [min(best[model][0], cold), min(best[model][1], warm)]
        (lc, lw), (gc, gw) = best["lift"], best["greenberg"]
        print(
            f"{name:<22} {lc:>11.2f} / {gc:<11.2f} {gc / lc:>6.2f} "
            f"{lw:>11.2f} / {gw:<11.2f} {gw / lw:>6.2f}"
        )


def breakdown(preset: str, repeat: int) -> None:
    """Print the time per point of a warm pitch sweep and of its stages [ms].

    The stages are module functions replaced by timed wrappers where their callers look
    them up (a stage inside another is counted in both; the wrappers add about 1 us per
    call). "rest" is the sweep's time outside ``analyze``: the configurations of the
    points, the continuation, the tracking of the modes.
    """
    import bearingless.analysis as analysis
    import bearingless.hub_fixed.equilibrium as equilibrium
    import bearingless.sweep.run as run
    from bearingless.sweep import sweep

    spent: dict[str, float] = collections.defaultdict(float)

    def timed(module: object, name: str, label: str) -> None:
        fn = getattr(module, name)

        @functools.wraps(fn)
        def wrapper(*args: object, **kwargs: object) -> object:
            t0 = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                spent[label] += time.perf_counter() - t0

        setattr(module, name, wrapper)

    stages = [
        (run, "analyze", "analyze (the point)"),
        (analysis, "solve_equilibrium", "  equilibrium"),
        (equilibrium, "solve_tip_pose", "    flexbeam pose solves"),
        (equilibrium.StepBatch, "evaluate", "    blade-load batches (+ linearization)"),
        (analysis, "linearize_hub_fixed", "  linearization"),
        (analysis, "hub_fixed_modes", "  modes (eigen-analysis, labels)"),
        (analysis, "blade_loading", "  blade loading (stall check)"),
        (run, "configured", "configuration of the point"),
        (run, "assignment", "tracking step (assignment)"),
    ]
    for module, name, label in stages:
        timed(module, name, label)
    build = analysis.RotorModel.from_config.__func__  # type: ignore[attr-defined]

    def from_config(cls: type, cfg: object) -> object:
        t0 = time.perf_counter()
        try:
            return build(cls, cfg)
        finally:
            spent["  RotorModel.from_config"] += time.perf_counter() - t0

    analysis.RotorModel.from_config = classmethod(from_config)  # type: ignore[assignment]
    cfg = load_config(preset)
    values = np.linspace(0.0, 0.3, 241)
    sweep(cfg, {"analysis.pitch": values})  # the kernels loaded, the caches warm
    best: tuple[float, dict[str, float]] = (np.inf, {})
    for _ in range(repeat):
        spent.clear()
        t0 = time.perf_counter()
        sweep(cfg, {"analysis.pitch": values})
        total = time.perf_counter() - t0
        if total < best[0]:
            best = (total, dict(spent))
    total, parts = best
    n = values.size
    print(f"{preset}, analysis.pitch = 0..0.3 (241 points), best of {repeat}: ms per point")
    print(f"  {'sweep':<36} {1e3 * total / n:6.3f}")
    for _, _, label in stages[:-2]:
        if label in parts:
            print(f"  {label:<36} {1e3 * parts[label] / n:6.3f}")
        if label == "analyze (the point)":
            name = "  RotorModel.from_config"
            print(f"  {name:<36} {1e3 * parts.get(name, 0.0) / n:6.3f}")
    for _, _, label in stages[-2:]:
        print(f"  {label:<36} {1e3 * parts.get(label, 0.0) / n:6.3f}")
    rest = total - parts["analyze (the point)"]
    print(f"  {'rest of the sweep (outside analyze)':<36} {1e3 * rest / n:6.3f}")


def main(presets: list[str], compile_times: bool) -> None:
    print(
        f"{'preset':<22} {'cold median/best [ms]':>22} {'warm median/best [ms]':>22} "
        f"{'iterations cold/warm':>21}"
    )
    for name in presets:
        cfg = load_config(name)
        rotor = RotorModel.from_config(cfg)
        theta = cfg.analysis.pitch
        eq0, _ = point(rotor, Target.pitch(theta))  # JIT warm-up and the neighbour
        eq1, _ = point(rotor, Target.pitch(theta + 0.005), eq0)
        cold = timings_ms(lambda r=rotor, t=theta: point(r, Target.pitch(t)))
        warm = timings_ms(lambda r=rotor, t=theta, g=eq0: point(r, Target.pitch(t + 0.005), g))
        print(
            f"{name:<22} {cold[0]:>12.2f} / {cold[1]:<7.2f} {warm[0]:>12.2f} / {warm[1]:<7.2f} "
            f"{eq0.iterations:>12}/{eq1.iterations}"
        )
    if compile_times:
        print(f"first hub-fixed point, empty numba cache: {compile_seconds(_FIRST_POINT):.1f} s")
        print(f"blade-load kernel compilation alone: {compile_seconds(_KERNEL_ONLY):.1f} s")


if __name__ == "__main__":
    default = ["nominal", "case-II", "case-III-L", "case-III-T", "case-IV-L", "case-IV-T"]
    args = [a for a in sys.argv[1:] if a not in ("--compile", "--airloads", "--breakdown")]
    if "--breakdown" in sys.argv[1:]:
        repeats = 5
        if "--repeat" in args:
            at = args.index("--repeat")
            repeats = int(args[at + 1])
            del args[at : at + 2]
        breakdown(args[0] if args else "nominal", repeats)
    elif "--airloads" in sys.argv[1:]:
        compare_airloads(args or default)
    else:
        main(args or default, "--compile" in sys.argv[1:])
