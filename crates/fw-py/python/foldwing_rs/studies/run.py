"""Running a design: one flutter sweep per sample, in local threads or on a
``dask.distributed`` cluster, with a resumable results file.

A task is :func:`run_sample`: plain data in (the case as TOML text, the
overrides of one sample, the speeds), plain data out (a dict), so it
pickles to any Dask worker; foldwing's Rust calls release the GIL, so local
threads run samples in parallel. Failures of a sample (bad values, a
mechanism, a solver that does not converge) are recorded in its row; the
study goes on.
"""

from __future__ import annotations

import concurrent.futures as cf
import hashlib
import json
import os
import uuid
import warnings
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from .design import check_keys

#: Result columns of a study, after the parameter columns.
RESULT_COLUMNS = [
    "critical_speed",  # [m/s] lowest instability (NaN when stable or failed)
    "critical_frequency_hz",  # [Hz] (0 for divergence, NaN when stable or failed)
    "kind",  # flutter | divergence | unstable_below_range | stable | error
    "divergence_speed",  # [m/s] (NaN when none in the speed range)
    "error_kind",  # None | input | solver (class name in error)
    "error",  # the message, None when the sample ran
]


def run_sample(
    case_toml: str,
    overrides: Mapping[str, float],
    speeds: Sequence[float] | None = None,
    solver: str = "fast",
) -> dict[str, Any]:
    """The flutter sweep of one sample: ``case_toml`` with ``overrides``
    ({key path: value}) over ``speeds`` [m/s] (default the case's grid).
    Returns the result columns (:data:`RESULT_COLUMNS`) as plain Python
    values; bad values and numerical failures are returned, not raised."""
    import foldwing_rs as fw

    out: dict[str, Any] = dict.fromkeys(RESULT_COLUMNS)
    try:
        case = fw.Case.from_toml_str(case_toml).with_overrides(dict(overrides))
        sp = None if speeds is None else np.asarray(speeds, dtype=float)
        res = fw.sweep(case, sp, solver=solver).to_dict()
    except ValueError as e:
        return {**out, "kind": "error", "error_kind": "input", "error": str(e)}
    except fw.SolverError as e:
        return {**out, "kind": "error", "error_kind": type(e).__name__, "error": str(e)}
    crit, div = res.get("critical"), res.get("divergence")
    out["kind"] = crit["kind"] if crit else "stable"
    out["critical_speed"] = float(crit["speed"]) if crit else None
    out["critical_frequency_hz"] = float(crit["frequency_hz"]) if crit else None
    out["divergence_speed"] = float(div["speed"]) if div else None
    return out


def _plain(v: Any) -> Any:
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, np.floating):
        return float(v)
    return v


def _drop_torn_tail(path) -> None:
    """Cut a last line without its newline (a write interrupted mid-line)
    so that appended records start on a line of their own."""
    if not os.path.exists(path):
        return
    with open(path, "rb+") as f:
        data = f.read()
        if data and not data.endswith(b"\n"):
            f.truncate(data.rfind(b"\n") + 1)


class Study:
    """A design run on one base case.

    ``case``: a :class:`foldwing_rs.Case`; ``design``: a DataFrame from
    :mod:`foldwing_rs.studies.design` (one row per sample, one column per
    parameter; ``design.attrs["keys"]`` maps a column to its case keys, a
    column without it is a key itself); ``overrides``: fixed overrides for
    every sample (a coarse lattice, a fold angle); ``speeds`` [m/s]: the
    sweep grid (default the case's); ``solver``: "fast" | "full".

    Keys are checked against the case when the study is built (ValueError
    naming the key); sample values are checked by the case when they run
    (recorded as the sample's error).
    """

    def __init__(
        self,
        case,
        design,
        *,
        overrides: Mapping[str, Any] | None = None,
        speeds: Sequence[float] | None = None,
        solver: str = "fast",
    ):
        if len(design) == 0:
            raise ValueError("design: zero samples")
        if design.index.has_duplicates:
            raise ValueError("design: duplicate sample numbers in the index")
        self.overrides = dict(overrides or {})
        self.case = case.with_overrides(self.overrides) if self.overrides else case
        self.design = design
        self.keys = {c: list(design.attrs.get("keys", {}).get(c, [c])) for c in design.columns}
        check_keys(
            self.case,
            [k for ks in self.keys.values() for k in ks],
            integer_ok=not design.attrs.get("continuous", False),
        )
        for c in design.columns:
            bad = ~np.isfinite(np.asarray(design[c], dtype=float))
            if bad.any():
                raise ValueError(f"{c}: non-finite value in sample {design.index[bad][0]}")
        self.speeds = None if speeds is None else [float(u) for u in speeds]
        self.solver = solver
        self.case_toml = self.case.to_toml()
        self.fingerprint = hashlib.sha256(
            json.dumps(
                [self.case_toml, self.speeds, solver, sorted(self.keys.items())]
            ).encode()
        ).hexdigest()[:16]
        #: Samples submitted by the last :meth:`run` (not those read back).
        self.executed = 0

    # --- one sample ---------------------------------------------------------

    def sample_overrides(self, sample) -> dict[str, float]:
        """The case overrides of one sample (every tied key gets the value;
        read cell by cell, so an integer column stays integer beside float
        ones)."""
        cell = self.design.at
        return {k: _plain(cell[sample, c]) for c, ks in self.keys.items() for k in ks}

    def _record(self, sample, result: Mapping[str, Any]) -> dict[str, Any]:
        cell = self.design.at
        inputs = {c: _plain(cell[sample, c]) for c in self.design.columns}
        return {"sample": _plain(sample), "study": self.fingerprint, **inputs, **result}

    # --- the results file ---------------------------------------------------

    def read_results(self, path) -> dict[Any, dict[str, Any]]:
        """The finished samples in a results file (JSON lines), by sample.
        A torn last line (an interrupted write) is ignored; a sample found
        twice keeps its last record; a record of another study (other case,
        speeds, solver or keys) or with other inputs for its sample number is
        a ValueError: that file belongs to a different study."""
        done: dict[Any, dict[str, Any]] = {}
        if path is None or not os.path.exists(path):
            return done
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
        for i, line in enumerate(lines):
            if not line.strip():
                continue
            try:
                rec = json.loads(line)
            except json.JSONDecodeError:
                if i == len(lines) - 1:
                    warnings.warn(f"{path}: ignoring a torn last line", stacklevel=3)
                    continue
                raise ValueError(f"{path}: line {i + 1} is not JSON") from None
            if rec.get("study") != self.fingerprint:
                raise ValueError(
                    f"{path}: line {i + 1} belongs to another study (case, speeds, solver "
                    "or keys differ); use a new results file"
                )
            s = rec["sample"]
            if s not in self.design.index:
                raise ValueError(f"{path}: line {i + 1}: sample {s} is not in the design")
            want = self._record(s, {})
            for c in self.design.columns:
                if rec.get(c) != want[c]:
                    raise ValueError(
                        f"{path}: line {i + 1}: sample {s} has {c} = {rec[c]}, the design "
                        f"{want[c]}; use a new results file"
                    )
            done[s] = rec
        return done

    # --- running ------------------------------------------------------------

    def run(
        self,
        executor: Any = None,
        *,
        results: str | os.PathLike | None = None,
        max_workers: int | None = None,
        progress: Callable[[int, int], None] | None = None,
    ):
        """Run every sample not yet in ``results`` and return the DataFrame of
        all samples (the design's columns, then :data:`RESULT_COLUMNS`,
        indexed by sample, in design order).

        ``executor``: ``None`` or ``"threads"`` for a local thread pool of
        ``max_workers`` threads (default: the CPU count), or a
        ``dask.distributed.Client``: each sample is one task (retried by Dask
        when a worker dies). ``results``: a JSON-lines file, appended to as
        samples finish, read back first (only unfinished samples run).
        ``progress(done, total)`` is called after each finished sample; an
        exception from it stops the study (the file keeps what finished)."""
        done = self.read_results(results)
        if results is not None:
            _drop_torn_tail(results)
        todo = [s for s in self.design.index if _plain(s) not in done]
        self.executed = 0
        out = None if results is None else open(results, "a", encoding="utf-8")
        total, count = len(self.design), len(done)

        def finish(sample, result):
            nonlocal count
            rec = self._record(sample, result)
            done[rec["sample"]] = rec
            if out is not None:
                out.write(json.dumps(rec) + "\n")
                out.flush()
            count += 1
            if progress is not None:
                progress(count, total)

        try:
            if todo:
                if executor is None or executor == "threads":
                    self._run_threads(todo, max_workers, finish)
                elif hasattr(executor, "submit") and hasattr(executor, "scheduler_info"):
                    self._run_dask(executor, todo, finish)
                else:
                    raise ValueError(
                        f"executor: expected None, 'threads' or a dask.distributed.Client, "
                        f"got {executor!r}"
                    )
        finally:
            if out is not None:
                out.close()
        return self._frame(done)

    def _args(self, sample):
        return (self.case_toml, self.sample_overrides(sample), self.speeds, self.solver)

    def _run_threads(self, todo, max_workers, finish):
        n = max_workers or os.cpu_count() or 1
        with cf.ThreadPoolExecutor(max_workers=n) as pool:
            futures = {}
            for s in todo:
                futures[pool.submit(run_sample, *self._args(s))] = s
                self.executed += 1
            try:
                for fut in cf.as_completed(futures):
                    finish(futures[fut], fut.result())
            except BaseException:
                for fut in futures:
                    fut.cancel()
                raise

    def _run_dask(self, client, todo, finish):
        from distributed import as_completed

        # Keys unique per run: a result still held by the scheduler from an
        # earlier run is never taken for this one.
        token = uuid.uuid4().hex[:8]
        futures = {}
        for s in todo:
            key = f"foldwing-sample-{self.fingerprint}-{token}-{_plain(s)}"
            futures[client.submit(run_sample, *self._args(s), key=key, pure=False)] = s
            self.executed += 1
        try:
            for fut in as_completed(list(futures)):
                finish(futures[fut], fut.result())
        except BaseException:
            client.cancel(list(futures))
            raise

    def _frame(self, done):
        import pandas as pd

        rows = [done[_plain(s)] for s in self.design.index if _plain(s) in done]
        cols = ["sample", *self.design.columns, *RESULT_COLUMNS]
        df = pd.DataFrame([{c: r.get(c) for c in cols} for r in rows], columns=cols)
        for c in ("critical_speed", "critical_frequency_hz", "divergence_speed"):
            df[c] = pd.to_numeric(df[c], errors="coerce").astype(float)
        return df.set_index("sample")
