"""Studies: many independent cases, each run once, written atomically, resumed after an
interruption, on a local process pool or a Dask distributed cluster (architecture §2).

A study is a list of :class:`Case` (a name, dotted scenario overrides, the SCF switch and a
seed) and an *evaluator*: a module-level function ``evaluate(case) -> dict`` of plain numbers
that the workers import by name. :func:`run_cases` skips the cases whose result file already
holds a finished result, submits the others, writes each result to ``cases/<name>.json`` the
moment it arrives (write to a temporary file, then rename), records a failing case with its
error and goes on. Results are returned in case order, so they do not depend on the number of
workers or on the order in which cases finish; every random stream is tied to the case's seed.

The case matrices of the paper's three studies (physics §16) are :func:`case_matrix`.
"""

from __future__ import annotations

import hashlib
import json
import multiprocessing
import os
import tempfile
import traceback
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import Executor, Future, ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from railwind.errors import ConfigError

Evaluator = Callable[["Case"], dict[str, Any]]

#: The paper's case matrices (physics §16): swept values with the others at the base case.
STUDIES: dict[str, list[dict[str, float]]] = {
    "vehicle-speed": [{"run.speed": v} for v in (40.0, 50.0, 60.0, 70.0, 80.0)],
    "wind-speed": [{"wind.U": u} for u in (20.0, 22.5, 25.0, 27.5, 30.0)],
    "discretization": [
        {**flow, "wind.dt_w": dt_w}
        for flow in (
            *({"wind.U": 25.0, "run.speed": v} for v in (40.0, 60.0, 80.0)),
            *({"wind.U": u, "run.speed": 60.0} for u in (20.0, 30.0)),
        )
        for dt_w in (0.01, 0.02, 0.05, 0.1, 0.2)
    ],
}


@dataclass(frozen=True)
class Case:
    """One run of a study: scenario overrides (dotted keys), the SCF switch and the seed."""

    name: str
    values: dict[str, Any] = field(default_factory=dict)
    scf: bool = True
    seed: int = 0

    def overrides(self) -> dict[str, Any]:
        """Every override of the run, the SCF switch and the seed included."""
        return {**self.values, "wind.scf": self.scf, "run.seed": self.seed}


#: Case statuses that are results: a run that completed, or stopped with its reason (the
#: same inputs stop it again). ``"failed"`` (an exception) is run again on resume.
FINISHED = ("ok", "derailed", "diverged")


@dataclass(frozen=True)
class CaseResult:
    """What one case left: ``status`` ``"ok"``, the run's own ``"derailed"`` or ``"diverged"``
    (with the summary of what it computed and its reason as ``error``), or ``"failed"`` (an
    exception, with its message)."""

    case: Case
    status: str
    summary: dict[str, Any] = field(default_factory=dict)
    error: str = ""


def case_matrix(study: str, *, seeds: int = 1) -> list[Case]:
    """The cases of ``study`` (one of :data:`STUDIES`), each with and without SCF, for seeds
    ``0..seeds−1``. Names are stable: ``<key>=<value>,…-scf|noscf-s<seed>``."""
    if study not in STUDIES:
        raise ConfigError(f"unknown study {study!r}; expected one of {', '.join(STUDIES)}")
    if int(seeds) != seeds or seeds < 1:
        raise ConfigError(f"seeds must be a positive integer, got {seeds!r}")
    cases = []
    for values in STUDIES[study]:
        label = ",".join(f"{k.split('.')[-1]}={v:g}" for k, v in values.items())
        for seed in range(int(seeds)):
            for scf in (True, False):
                tag = "scf" if scf else "noscf"
                cases.append(Case(f"{label}-{tag}-s{seed}", dict(values), scf, seed))
    return cases


def run_cases(
    cases: Sequence[Case],
    evaluate: Evaluator,
    out: str | Path,
    *,
    workers: int = 1,
    scheduler: str | None = None,
    progress: Callable[[CaseResult], None] | None = None,
    fingerprint: str = "",
) -> list[CaseResult]:
    """Runs every case not yet finished under ``out`` and returns all results in case order.

    ``fingerprint`` names what else the results depend on (the base scenario, the code's
    version: :func:`fingerprint`); a stored case with another one is stale and runs again.

    ``workers`` > 1 uses a local process pool (start method ``forkserver``, one native thread
    per worker); ``scheduler`` (a Dask scheduler address such as ``tcp://host:8786``) sends the
    cases to that Dask cluster instead. ``progress`` is called once per finished case (also
    for the ones found finished on disk).
    """
    names = [c.name for c in cases]
    if len(set(names)) != len(names):
        raise ConfigError("case names must be unique")
    folder = Path(out) / "cases"
    folder.mkdir(parents=True, exist_ok=True)
    done = {c.name: r for c in cases if (r := _load(folder, c, fingerprint)) is not None}
    for result in done.values():
        if progress:
            progress(result)
    todo = [c for c in cases if c.name not in done]
    for result in _execute(todo, evaluate, workers, scheduler):
        _store(folder, result, fingerprint)
        done[result.case.name] = result
        if progress:
            progress(result)
    return [done[name] for name in names]


def evaluate_safely(evaluate: Evaluator, case: Case) -> CaseResult:
    """Runs one case in a worker; any exception becomes a ``failed`` result with its message.
    A summary whose ``status`` is not ``"completed"`` (a run that derailed or diverged) keeps
    that status, its ``detail`` as the error, and what it computed."""
    os.environ["RAILWIND_THREADS"] = "1"  # workers × threads must not exceed the machine
    try:
        summary = json.loads(json.dumps(evaluate(case)))
    except Exception as error:  # a failing case is recorded, the study goes on
        detail = traceback.format_exception_only(type(error), error)[-1].strip()
        return CaseResult(case, "failed", error=detail)
    run_status = summary.get("status", "completed")
    if run_status != "completed":
        return CaseResult(case, str(run_status), summary, str(summary.get("detail", "")))
    return CaseResult(case, "ok", summary=summary)


def _execute(
    cases: Iterable[Case], evaluate: Evaluator, workers: int, scheduler: str | None
) -> Iterable[CaseResult]:
    cases = list(cases)
    if not cases:
        return
    if scheduler is not None:
        client = _dask_client(scheduler)
        try:
            yield from _execute_on(client.get_executor(pure=False), cases, evaluate)
        finally:
            client.close()
    elif workers > 1:
        context = multiprocessing.get_context("forkserver")
        with ProcessPoolExecutor(max_workers=int(workers), mp_context=context) as pool:
            yield from _execute_on(pool, cases, evaluate)
    else:
        for case in cases:
            yield evaluate_safely(evaluate, case)


def _execute_on(executor: Executor, cases: list[Case], evaluate: Evaluator):
    futures: list[Future] = [executor.submit(evaluate_safely, evaluate, c) for c in cases]
    try:
        for future in as_completed(futures):
            yield future.result()
    finally:
        for future in futures:
            future.cancel()


def _dask_client(scheduler: str):
    try:
        from distributed import Client
    except ImportError:
        raise ConfigError("--scheduler needs Dask: pip install 'railwind[dask]'") from None
    try:
        return Client(scheduler, timeout="10s")
    except OSError as error:
        raise ConfigError(f"cannot reach the Dask scheduler {scheduler!r}: {error}") from None


def fingerprint(base: dict[str, Any]) -> str:
    """A short hash of the base scenario and railwind's version: results stored under another
    fingerprint were computed from something else."""
    from railwind import __version__

    text = json.dumps({"base": base, "version": __version__}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _store(folder: Path, result: CaseResult, fingerprint: str) -> None:
    payload = json.dumps({**asdict(result), "fingerprint": fingerprint}, indent=2, sort_keys=True)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".tmp-", suffix=".json")
    with os.fdopen(fd, "w", encoding="utf-8") as handle:
        handle.write(payload)
    os.replace(tmp, folder / f"{result.case.name}.json")


def _load(folder: Path, case: Case, fingerprint: str) -> CaseResult | None:
    """The stored result of ``case`` if it finished (:data:`FINISHED`) with the same overrides
    and fingerprint; failed cases and unreadable or stale files are run again."""
    path = folder / f"{case.name}.json"
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    try:
        stored = Case(**data.get("case", {}))
    except TypeError:  # a case file of another layout: run the case again
        return None
    if (
        data.get("status") not in FINISHED
        or stored != _normalized(case)
        or data.get("fingerprint", "") != fingerprint
    ):
        return None
    return CaseResult(stored, data["status"], data.get("summary", {}), data.get("error", ""))


def _normalized(case: Case) -> Case:
    """The case as it reads back from JSON (tuples become lists, keys strings)."""
    return Case(**json.loads(json.dumps(asdict(case))))


# ---------------------------------------------------------------------------------------------
# The paper's studies: coupled runs, tables
# ---------------------------------------------------------------------------------------------


def simulate_case(base: dict[str, Any], case: Case) -> dict[str, Any]:
    """Evaluator of the paper's studies: the coupled run of ``base`` (a scenario as a dict)
    with the case's overrides; returns the flattened summary (``vehicle.…``, ``bridge.…``,
    and ``status``/``detail``, so that a derailed or diverged run is recorded as such)."""
    from railwind.scenario import Scenario
    from railwind.simulation import simulate

    scenario = Scenario.from_dict(base).with_values(case.overrides())
    return flatten(simulate(scenario).summary)  # a stopped run keeps its status and detail


def flatten(summary: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """``{"vehicle": {"x": 1}}`` → ``{"vehicle.x": 1}``."""
    out: dict[str, Any] = {}
    for key, value in summary.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out |= flatten(value, f"{name}.")
        else:
            out[name] = value
    return out


#: Confidence level of the intervals over seeds.
CONFIDENCE = 0.95

#: The swept parameter of each study, as the tables and figures show it.
SWEPT = {"vehicle-speed": "run.speed", "wind-speed": "wind.U", "discretization": "ds"}


def confidence_halfwidth(xs: Sequence[float], level: float = CONFIDENCE) -> float | None:
    """Half-width of the Student-t confidence interval of the mean of ``xs`` (independent
    samples, one per seed): ``t_{(1+level)/2, n−1} · s/√n`` with the sample std ``s``; ``None``
    for fewer than two samples."""
    import numpy as np
    from scipy.stats import t

    if len(xs) < 2:
        return None
    sem = float(np.std(xs, ddof=1)) / len(xs) ** 0.5
    return float(t.ppf(0.5 + level / 2, len(xs) - 1)) * sem


def aggregate(results: Sequence[CaseResult]) -> list[dict[str, Any]]:
    """One row per swept value and SCF switch: mean, spread (sample std) and 95 % confidence
    half-width (Student t) over the seeds of every numeric index, and the relative error of
    the run without SCF against the one with, ``(R_noSCF − R_SCF)/R_SCF × 100`` (physics §15;
    also against R_noSCF). The error's interval comes from the per-seed errors: runs with and
    without SCF of one seed share their turbulence, so the pairs are compared seed by seed."""
    import numpy as np

    groups: dict[tuple, dict[int, dict[str, Any]]] = {}
    for r in results:
        if r.status == "ok":
            key = (tuple(sorted(r.case.values.items())), r.case.scf)
            groups.setdefault(key, {})[r.case.seed] = r.summary
    rows = {}
    for (values, scf), by_seed in groups.items():
        summaries = list(by_seed.values())
        row: dict[str, Any] = {**dict(values), "scf": scf, "seeds": len(summaries)}
        if "wind.dt_w" in row and "run.speed" in row:
            row["ds"] = row["wind.dt_w"] * row["run.speed"]  # discrete length interval, m
        for name in summaries[0]:
            xs = [s.get(name) for s in summaries]
            if all(_number(x) for x in xs):
                row[f"{name}.mean"] = float(np.mean(xs))
                row[f"{name}.std"] = float(np.std(xs, ddof=1)) if len(xs) > 1 else 0.0
                row[f"{name}.ci95"] = confidence_halfwidth(xs)
        rows[(values, scf)] = row
    for (values, scf), row in rows.items():
        other = rows.get((values, True))
        if scf or other is None:
            continue
        for name in [k.removesuffix(".mean") for k in row if k.endswith(".mean")]:
            ref = other.get(f"{name}.mean")
            if not ref:
                continue
            value = row[f"{name}.mean"]
            row[f"{name}.error_pct"] = (value - ref) / ref * 100.0
            if value:
                row[f"{name}.error_pct_noscf_ref"] = (value - ref) / value * 100.0
            paired = _paired_errors(groups[(values, False)], groups[(values, True)], name)
            row[f"{name}.error_pct.ci95"] = confidence_halfwidth(paired)
    return list(rows.values())


def _number(x: Any) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool)


def _paired_errors(noscf: dict[int, dict], scf: dict[int, dict], name: str) -> list[float]:
    """Per-seed relative errors (%) of index ``name`` over the seeds both runs finished."""
    out = []
    for seed in sorted(noscf.keys() & scf.keys()):
        a, b = noscf[seed].get(name), scf[seed].get(name)
        if _number(a) and _number(b) and b:
            out.append((a - b) / b * 100.0)
    return out


def deviations(rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """The discretization study as the paper's Table 5: for each flow (``wind.U``,
    ``run.speed``) and SCF switch, the relative deviation (%) of every index at each
    ``wind.dt_w`` from its value at the finest ``wind.dt_w`` of that flow,
    ``(R(Δt_w) − R(Δt_w,min)) / R(Δt_w,min) × 100``, with the discrete length interval
    ``ds = V·Δt_w`` (m). ``rows``: the output of :func:`aggregate`. (The paper's reference is
    Δs = 1 m; ours is the finest Δt_w of the matrix, Δs = 0.4–0.8 m.)"""
    flows: dict[tuple, list[dict[str, Any]]] = {}
    for row in rows:
        if "wind.dt_w" not in row:
            raise ConfigError("deviations need rows with wind.dt_w (the discretization study)")
        flow = (row.get("wind.U"), row.get("run.speed"), row["scf"])
        flows.setdefault(flow, []).append(row)
    out = []
    for (U, V, scf), group in flows.items():
        group = sorted(group, key=lambda r: r["wind.dt_w"])
        ref = group[0]
        for row in group:
            dev: dict[str, Any] = {
                "wind.U": U,
                "run.speed": V,
                "scf": scf,
                "wind.dt_w": row["wind.dt_w"],
                "ds": row.get("ds"),
                "reference_dt_w": ref["wind.dt_w"],
            }
            for key, value in row.items():
                # indices only: run facts (timing, step counts, the static residual) vary
                # with the machine and the solver, not with the discretization
                if key.startswith(("timing.", "equilibrium.", "seed")):
                    continue
                if key.endswith(".mean") and ref.get(key):
                    dev[f"{key.removesuffix('.mean')}.deviation_pct"] = (
                        (value - ref[key]) / ref[key] * 100.0
                    )
            out.append(dev)
    return out


def write_table(rows: Sequence[dict[str, Any]], path: str | Path) -> Path:
    """Rows of dicts as CSV, the union of their keys as columns (in first-seen order)."""
    import csv

    columns: list[str] = []
    for row in rows:
        columns += [k for k in row if k not in columns]
    path = Path(path)
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, fieldnames=columns)
        writer.writeheader()
        writer.writerows(rows)
    return path
