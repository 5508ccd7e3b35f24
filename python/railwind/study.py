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


@dataclass(frozen=True)
class CaseResult:
    """What one case left: ``status`` ``"ok"`` or ``"failed"``, its summary or its error."""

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
) -> list[CaseResult]:
    """Runs every case not yet finished under ``out`` and returns all results in case order.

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
    done = {c.name: r for c in cases if (r := _load(folder, c)) is not None}
    for result in done.values():
        if progress:
            progress(result)
    todo = [c for c in cases if c.name not in done]
    for result in _execute(todo, evaluate, workers, scheduler):
        _store(folder, result)
        done[result.case.name] = result
        if progress:
            progress(result)
    return [done[name] for name in names]


def evaluate_safely(evaluate: Evaluator, case: Case) -> CaseResult:
    """Runs one case in a worker; any exception becomes a ``failed`` result with its message."""
    os.environ["RAILWIND_THREADS"] = "1"  # workers × threads must not exceed the machine
    try:
        summary = evaluate(case)
    except Exception as error:  # a failing case is recorded, the study goes on
        detail = traceback.format_exception_only(type(error), error)[-1].strip()
        return CaseResult(case, "failed", error=detail)
    return CaseResult(case, "ok", summary=json.loads(json.dumps(summary)))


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


def _store(folder: Path, result: CaseResult) -> None:
    payload = json.dumps(asdict(result), indent=2, sort_keys=True)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".tmp-", suffix=".json")
    with os.fdopen(fd, "w", encoding="utf-8") as handle:
        handle.write(payload)
    os.replace(tmp, folder / f"{result.case.name}.json")


def _load(folder: Path, case: Case) -> CaseResult | None:
    """The stored result of ``case`` if it finished with the same overrides; failed cases and
    unreadable or stale files are run again."""
    path = folder / f"{case.name}.json"
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    stored = Case(**data.get("case", {}))
    if data.get("status") != "ok" or stored != _normalized(case):
        return None
    return CaseResult(stored, "ok", summary=data.get("summary", {}))


def _normalized(case: Case) -> Case:
    """The case as it reads back from JSON (tuples become lists, keys strings)."""
    return Case(**json.loads(json.dumps(asdict(case))))


# ---------------------------------------------------------------------------------------------
# The paper's studies: coupled runs, tables
# ---------------------------------------------------------------------------------------------


def simulate_case(base: dict[str, Any], case: Case) -> dict[str, Any]:
    """Evaluator of the paper's studies: the coupled run of ``base`` (a scenario as a dict)
    with the case's overrides; returns the flattened summary (``vehicle.…``, ``bridge.…``)."""
    from railwind.scenario import Scenario
    from railwind.simulation import simulate

    scenario = Scenario.from_dict(base).with_values(case.overrides())
    result = simulate(scenario)
    if result.status != "completed":
        raise RuntimeError(f"run {result.status}: {result.summary['detail']}")
    return flatten(result.summary)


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


def aggregate(results: Sequence[CaseResult]) -> list[dict[str, Any]]:
    """One row per swept value and SCF switch: mean and spread (sample std) over the seeds of
    every numeric index, and the relative error of the run without SCF against the one with,
    ``(R_noSCF − R_SCF)/R_SCF × 100`` (physics §15; also against R_noSCF)."""
    import numpy as np

    groups: dict[tuple, list[dict[str, Any]]] = {}
    for r in results:
        if r.status == "ok":
            key = (tuple(sorted(r.case.values.items())), r.case.scf)
            groups.setdefault(key, []).append(r.summary)
    rows = []
    for (values, scf), summaries in groups.items():
        row: dict[str, Any] = {**dict(values), "scf": scf, "seeds": len(summaries)}
        for name in summaries[0]:
            xs = [s.get(name) for s in summaries]
            if all(isinstance(x, int | float) and not isinstance(x, bool) for x in xs):
                row[f"{name}.mean"] = float(np.mean(xs))
                row[f"{name}.std"] = float(np.std(xs, ddof=1)) if len(xs) > 1 else 0.0
        rows.append(row)
    by_key = {key: row for row, key in zip(rows, groups, strict=True)}
    for (values, scf), row in by_key.items():
        other = by_key.get((values, True))
        if scf or other is None:
            continue
        for name, value in list(row.items()):
            if name.endswith(".mean") and name in other and other[name]:
                base = name.removesuffix(".mean")
                row[f"{base}.error_pct"] = (value - other[name]) / other[name] * 100.0
                if value:
                    row[f"{base}.error_pct_noscf_ref"] = (value - other[name]) / value * 100.0
    return rows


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
