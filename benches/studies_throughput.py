#!/usr/bin/env python3
"""Throughput of foldwing_rs.studies, measured side by side in one run:
samples per second of one duke flutter study in 2 local threads and on a
dask LocalCluster of 2 worker processes (1 thread each), and the per-task
overhead of the Dask path against the time of one duke sweep.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benches/studies_throughput.py [SAMPLES]

The samples are the full duke case (speeds 5-40 m/s by 0.25) at different
hinge stiffnesses K_A. The overhead is the wall time of a task that
receives the same payload (case TOML, overrides, speeds) and returns a
result row without solving, measured through the same scheduler; it is
compared with the mean time of one duke sweep run alone. A benchmark,
run by hand (scripts/test.sh only compiles it); docs/uncertainty.md quotes
its figures.
"""

from __future__ import annotations

import logging
import sys
import time

import numpy as np

import foldwing_rs as fw
from foldwing_rs import studies as st


def noop(case_toml, overrides, speeds, solver):
    """The payload of a study task, without the sweep."""
    return {"critical_speed": float(len(case_toml) + len(overrides) + len(speeds or ()))}


def main(n: int = 16) -> None:
    import distributed

    case = fw.Case.duke()
    design = st.full_grid({"B.hinge.stiffness": list(np.linspace(0.10, 0.40, n))})
    study = st.Study(case, design)

    # One sweep at a time in this process (the unit of work; the sweep's
    # own rayon pool as in a study).
    times = []
    for k in range(3):
        t = time.perf_counter()
        st.run_sample(*study._args(k))
        times.append(time.perf_counter() - t)
    t_sweep = float(np.mean(times))

    t = time.perf_counter()
    local = study.run("threads", max_workers=2)
    t_local = time.perf_counter() - t

    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        silence_logs=logging.ERROR,
    ) as cluster, distributed.Client(cluster) as client:
        client.run(lambda: __import__("foldwing_rs").__version__)  # import on the workers
        t = time.perf_counter()
        dist = study.run(client)
        t_dask = time.perf_counter() - t
        m = 4 * n
        args = [study._args(k % n) for k in range(m)]
        t = time.perf_counter()
        futs = [client.submit(noop, *a, pure=False) for a in args]
        client.gather(futs)
        # Worker time per task: the wall time of m tasks on 2 busy workers, x 2.
        t_noop = 2 * (time.perf_counter() - t) / m

    same = local.equals(dist)
    print(f"samples: {n} duke sweeps (speeds 5-40 m/s by 0.25), results identical: {same}")
    print(f"one duke sweep, alone:              {t_sweep:8.3f} s")
    print(f"local, 2 threads:                   {n / t_local:8.3f} samples/s ({t_local:.2f} s)")
    print(f"LocalCluster, 2 worker processes:   {n / t_dask:8.3f} samples/s ({t_dask:.2f} s)")
    print(f"ratio cluster / local:              {t_local / t_dask:8.3f}")
    print(
        f"per-task overhead (empty task):     {1e3 * t_noop:8.2f} ms = "
        f"{100 * t_noop / t_sweep:.2f} % of one sweep"
    )
    per_sample = 2 * t_dask / n
    print(
        f"worker time per sample on the cluster: {per_sample:.3f} s "
        f"({100 * (per_sample / t_sweep - 1):+.1f} % against one sweep alone)"
    )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 16)
