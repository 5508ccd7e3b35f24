"""Cost of a coupled run through the Python API: the default crossing (one CRH3 car at 60 m/s
over 10 spans with irregularities and wind, Δt = 1e-4 s), split into its parts.

Parts: the core's build (bridge modes, contact tables), static equilibrium and time integration
(from the native run's own clocks), and the rest (wind-load synthesis with the SCF integrals,
irregularities, the summary) as the outer wall time minus the native call. The real-time factor
is wall time over simulated time, for the integration alone and for the whole call.

    pip install ".[bench]" && python benches/coupled_run.py [--repeat 3] [--set key=value ...]

For scale: a published real-time railway multibody code needs a real-time factor of 0.26 for a
full vehicle with linear Kalker creep. The wheel that `pip install` builds uses the
``ci`` profile in CI (release with debug assertions); a plain ``maturin build --release`` is a
little faster.
"""

from __future__ import annotations

import argparse
import time

import railwind
from railwind.scenario import parse_assignment


def one_run(scenario: railwind.Scenario) -> dict[str, float]:
    """Times one run; every figure in seconds except the counts and ratios."""
    started = time.perf_counter()
    result = railwind.simulate(scenario)
    total = time.perf_counter() - started
    info, timing = result.info, result.summary["timing"]
    steps = info["steps"]
    simulated = timing["simulated_s"]
    return {
        "total": total,
        "native": timing["wall_s"],
        "build": info["build_s"],
        "static": info["static_s"],
        "integration": info["integration_s"],
        "python": total - timing["wall_s"],
        "simulated": simulated,
        "steps": steps,
        "us_per_step": info["integration_s"] / steps * 1e6,
        "newton_per_step": info["newton_iterations"] / steps,
        "factorizations": info["factorizations"],
        "rtf_integration": info["integration_s"] / simulated,
        "rtf_total": total / simulated,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs; the fastest is reported")
    parser.add_argument("--set", action="append", default=[], help="scenario override key=value")
    args = parser.parse_args()
    scenario = railwind.Scenario.default()
    if args.set:
        scenario = scenario.with_values(dict(parse_assignment(a) for a in args.set))
    runs = [one_run(scenario) for _ in range(args.repeat)]
    best = min(runs, key=lambda r: r["total"])
    print(f"default crossing, best of {args.repeat}: {best['simulated']:.2f} s simulated")
    print(f"  {best['steps']} steps, {best['us_per_step']:.1f} µs per step")
    print(
        f"  {best['newton_per_step']:.2f} Newton corrections per step, "
        f"{best['factorizations']} factorizations"
    )
    for part in ("build", "static", "integration", "python"):
        print(f"  {part:<12} {best[part]:7.3f} s  ({100 * best[part] / best['total']:4.1f} %)")
    print(f"  {'total':<12} {best['total']:7.3f} s")
    print(
        f"  real-time factor: {best['rtf_integration']:.3f} (integration), "
        f"{best['rtf_total']:.3f} (whole call)"
    )


if __name__ == "__main__":
    main()
