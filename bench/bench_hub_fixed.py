"""Benchmark: one hub-fixed point (equilibrium + linearization + eigenvalues).

Targets (issue 4): under 5 ms from cold (no starting guess) and under 2 ms warm-started
from a neighbouring point (theta_0.75 + 0.005 rad). Run:

    python bench/bench_hub_fixed.py [PRESET ...]

Prints the median of repeated runs per preset, in milliseconds, one core.
"""

from __future__ import annotations

import statistics
import sys
import time

from bearingless.analysis import hub_fixed_modes
from bearingless.config import load_config
from bearingless.equilibrium import RotorModel, solve_equilibrium
from bearingless.linearize import linearize_hub_fixed


def point(rotor: RotorModel, target: tuple[str, float], guess=None):
    eq = solve_equilibrium(rotor, target, guess=guess)
    return eq, hub_fixed_modes(rotor, linearize_hub_fixed(rotor, eq))


def median_ms(fn, repeat: int = 50) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * statistics.median(times)


def main(presets: list[str]) -> None:
    print(f"{'preset':<22} {'cold [ms]':>10} {'warm [ms]':>10} {'iterations cold/warm':>22}")
    for name in presets:
        cfg = load_config(name)
        rotor = RotorModel.from_config(cfg)
        theta = cfg.analysis.pitch
        eq0, _ = point(rotor, ("pitch", theta))  # JIT warm-up and the neighbour
        eq1, _ = point(rotor, ("pitch", theta + 0.005), eq0)
        cold = median_ms(lambda r=rotor, t=theta: point(r, ("pitch", t)))
        warm = median_ms(lambda r=rotor, t=theta, g=eq0: point(r, ("pitch", t + 0.005), g))
        print(f"{name:<22} {cold:>10.2f} {warm:>10.2f} {eq0.iterations:>12}/{eq1.iterations}")


if __name__ == "__main__":
    default = ["nominal", "case-II", "case-III-L", "case-III-T", "case-IV-L", "case-IV-T"]
    main(sys.argv[1:] or default)
