"""Cost of the line field (``wind.car_load_model = "field"``): one fixed-point u and w field
along the default crossing (10 spans plus approach and run-out, the car's load points 0.5 m
apart, the deck nodes), over its synthesis period at Δt_w, and the car's sampling of it.

Times the synthesis of the field alone (``LineField.synthesize`` at the nodes the run needs),
then the whole ``sample_line_field`` + ``field_car_loads`` call, and compares them with the
wall time of the default run in the field mode. The fastest of ``--repeat`` is reported.

    pip install ".[bench]" && python benches/line_field.py [--repeat 5] [--set key=value ...]
"""

from __future__ import annotations

import argparse
import time

import railwind
from railwind.bridge import Bridge
from railwind.scenario import parse_assignment
from railwind.simulation import load_period
from railwind.vehicle import VehicleParams
from railwind.wind.line_field import MIN_PERIOD, LineField, field_car_loads, sample_line_field


def best(repeat: int, work) -> tuple[float, object]:
    """The fastest wall time (s) of ``repeat`` calls of ``work`` and its last result."""
    times, out = [], None
    for _ in range(repeat):
        started = time.perf_counter()
        out = work()
        times.append(time.perf_counter() - started)
    return min(times), out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=5, help="calls; the fastest is reported")
    parser.add_argument("--set", action="append", default=[], help="scenario override key=value")
    args = parser.parse_args()
    s = railwind.Scenario.default().with_values({"wind.car_load_model": "field"})
    if args.set:
        s = s.with_values(dict(parse_assignment(a) for a in args.set))
    flat = VehicleParams.crh3().flat()
    bridge = Bridge(**{k: v for k, v in s.bridge.model_dump().items() if v is not None})
    spec = bridge.resolved()
    length = spec["spans"] * spec["span_length"]
    car = flat["carbody.length"]
    x_start = -(s.track.approach_before + car / 2)
    duration = (length + s.track.approach_after + car / 2 - x_start) / s.run.speed
    w = s.wind
    common = dict(U=w.U, V=s.run.speed, z=w.z, dt_w=w.dt_w, duration=load_period(duration + w.dt_w))

    def sample():
        samples = sample_line_field(
            **common, seed=0, x_start=x_start, L=w.car.length, deck_x=bridge.deck_nodes()
        )
        return samples, field_car_loads(samples, U=w.U, cg_height=flat["carbody.cg_height"])

    sampled_s, (samples, _) = best(args.repeat, sample)
    grid_dt = common["dt_w"]
    nodes = samples.nodes
    # the same number of nodes at 0.5 m: the synthesis cost depends on the count only
    field_s, _ = best(
        args.repeat,
        lambda: LineField.synthesize(
            [i * 0.5 for i in range(nodes)], U=w.U, z=w.z, dt=grid_dt,
            duration=max(common["duration"], MIN_PERIOD), seed=0,
        ),
    )  # fmt: skip
    run_s, result = best(1, lambda: railwind.simulate(s))
    print(f"crossing: {spec['spans']} spans, {duration:.2f} s at V = {s.run.speed} m/s")
    period = max(common["duration"], MIN_PERIOD)
    print(f"field: {nodes} nodes, {period:g} s at {grid_dt} s, u and w: {field_s * 1e3:.1f} ms")
    print(
        f"field + sampling + loads: {sampled_s * 1e3:.1f} ms = "
        f"{100 * sampled_s / run_s:.1f} % of the run's {run_s:.2f} s "
        f"(status {result.status}, wind_s {result.summary['timing']['wind_s'] * 1e3:.1f} ms)"
    )


if __name__ == "__main__":
    main()
