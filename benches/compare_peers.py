"""railwind's wind synthesis against PyConTurb on the same case, in the same run.

Case: a bridge-deck field of ``--points`` points (default 100, 2 m apart) × 600 s at 20 Hz
(12 000 samples), u only, Simiu spectrum at z = 20 m, U = 25 m/s, Davenport coherence with
C = 7. PyConTurb's IEC coherence ``exp(−12 r sqrt((f/u_ref)² + (0.12/l_c)²))`` becomes exactly
Davenport's with ``u_ref = 12 U / C`` and an infinite ``l_c``. Both run with one BLAS thread
(PyConTurb's fastest setting here); railwind with one and with all its threads.

Also timed: railwind's dense-factorization path at 100 and 400 points, the double-index form,
one process of 2^20 samples, and the Markov field at three sizes to show how the cost grows.

    pip install ".[bench]" && python benches/compare_peers.py [--repeat 5] [--skip-peer]
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy loads its BLAS
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import time
from collections.abc import Callable

import numpy as np

import railwind.wind as w

U, Z, C, DT, DURATION = 25.0, 20.0, 7.0, 0.05, 600.0


def best_of(repeat: int, work: Callable[[], object]) -> tuple[float, object]:
    """Best wall time (s) of ``repeat`` runs, and the last result."""
    times, result = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = work()
        times.append(time.perf_counter() - start)
    return min(times), result


def with_threads(count: int, work: Callable[[], object]) -> Callable[[], object]:
    def run():
        os.environ["RAILWIND_THREADS"] = str(count)
        return work()

    return run


def railwind_field(x, *, duration=DURATION, **kw):
    return w.synthesize_field(x, U=U, z=Z, C=C, dt=DT, duration=duration, seed=1, **kw)


def pyconturb_field(x):
    import pandas as pd  # noqa: F401  (PyConTurb's data frames)
    from pyconturb import gen_spat_grid, gen_turb

    spat_df = gen_spat_grid(x, [Z], comps=[0])
    nt = round(DURATION / DT)
    lines = np.arange(1, nt // 2) / DURATION
    sigma = float(np.sqrt(np.sum(w.ground_spectrum("u", lines, U=U, z=Z)) / DURATION))

    def spec(f, spat_df, **_):
        s = w.ground_spectrum("u", np.asarray(f, dtype=float), U=U, z=Z)
        return np.repeat(s[:, None], spat_df.shape[1], axis=1)

    turb = gen_turb(
        spat_df,
        T=DURATION,
        nt=nt,
        coh_model="iec",
        u_ref=12.0 * U / C,
        l_c=1e12,
        wsp_func=lambda spat_df, **_: np.zeros(spat_df.shape[1]),
        sig_func=lambda spat_df, **_: np.full(spat_df.shape[1], sigma),
        spec_func=spec,
        seed=1,
        nf_chunk=64,
    )
    return turb.to_numpy().T


def adjacent_root_coherence(field, dx, band=(0.05, 0.3)):
    from scipy import signal

    f, msc = signal.coherence(field[0], field[1], fs=1 / DT, nperseg=1024)
    sel = (f >= band[0]) & (f < band[1])
    return float(np.sqrt(msc[sel]).mean()), float(np.exp(-C * f[sel] * dx / U).mean())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=100)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--skip-peer", action="store_true", help="do not run PyConTurb")
    args = parser.parse_args()
    x = 2.0 * np.arange(args.points)
    cores = len(os.sched_getaffinity(0))
    rows: list[tuple[str, float]] = []

    t1, ours = best_of(args.repeat, with_threads(1, lambda: railwind_field(x)))
    tn, _ = best_of(args.repeat, with_threads(cores, lambda: railwind_field(x)))
    rows += [
        (f"railwind Markov, {args.points} pts, 1 thread", t1),
        (f"railwind Markov, {args.points} pts, {cores} threads", tn),
    ]
    print(
        f"railwind: variance {ours.var(axis=1).mean():.3f} m²/s², adjacent root-coherence "
        "%.3f (target %.3f)" % adjacent_root_coherence(ours, 2.0)
    )
    if not args.skip_peer:
        tp, peer = best_of(max(1, args.repeat // 2), lambda: pyconturb_field(x))
        rows.append((f"PyConTurb, {args.points} pts, 1 BLAS thread", tp))
        print(
            f"PyConTurb: variance {peer.var(axis=1).mean():.3f} m²/s², adjacent root-coherence "
            "%.3f (target %.3f)" % adjacent_root_coherence(peer, 2.0)
        )

    for points in (100, 400):
        xd = 2.0 * np.arange(points)
        td, (_, info) = best_of(
            max(1, args.repeat // 2),
            with_threads(cores, lambda xd=xd: railwind_field(xd, method="dense", report=True)),
        )
        rows.append(
            (f"railwind dense, {points} pts ({info['frequencies_factored']} factorizations)", td)
        )
    tdi, _ = best_of(
        max(1, args.repeat // 2), with_threads(cores, lambda: railwind_field(x, indexing="double"))
    )
    rows.append((f"railwind double-index, {args.points} pts", tdi))

    n = np.geomspace(1e-3, 10.0, 200)
    psd = w.ground_spectrum("u", n, U=U, z=Z)
    big = 2**20
    tbig, _ = best_of(args.repeat, lambda: w.synthesize(n, psd, dt=DT, duration=big * DT, seed=1))
    rows.append(("railwind one process, 2^20 samples", tbig))

    print("\nscaling of the Markov field (1 thread), ms:")
    print("points \\ samples " + "".join(f"{s:>10d}" for s in (6000, 12000, 24000)))
    for points in (50, 100, 200):
        xs = 2.0 * np.arange(points)
        cells = [
            best_of(
                args.repeat, with_threads(1, lambda xs=xs, s=s: railwind_field(xs, duration=s * DT))
            )[0]
            for s in (6000, 12000, 24000)
        ]
        print(f"{points:>16d} " + "".join(f"{1e3 * c:>10.1f}" for c in cells))

    print("\ncase timings (best of runs):")
    for name, seconds in rows:
        print(f"  {name:<58s} {1e3 * seconds:10.1f} ms")
    if not args.skip_peer:
        print(
            f"\nspeed-up over PyConTurb: {tp / t1:.0f}× (1 thread), "
            f"{tp / tn:.0f}× ({cores} threads)"
        )


if __name__ == "__main__":
    main()
