"""Statistics of a study's results: Monte Carlo moments and percentiles of
the critical speed and frequency, and Sobol indices (SALib)."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from .design import Distribution, salib_problem


def statistics(results, columns: Sequence[str] = ("critical_speed", "critical_frequency_hz")):
    """Monte Carlo statistics of ``columns`` over the samples that ran and
    became unstable (kind flutter or divergence): count, mean, standard
    deviation, the standard error of the mean, min, 5/25/50/75/95 %
    percentiles, max; plus how many samples were stable, unstable below the
    speed range or failed (a DataFrame, one column per quantity)."""
    import pandas as pd

    ok = results["kind"].isin(["flutter", "divergence"])
    stats = {}
    for c in columns:
        x = results.loc[ok, c].to_numpy(dtype=float)
        q = np.percentile(x, [5, 25, 50, 75, 95]) if len(x) else [np.nan] * 5
        std = float(np.std(x, ddof=1)) if len(x) > 1 else np.nan
        stats[c] = {
            "count": len(x),
            "mean": float(np.mean(x)) if len(x) else np.nan,
            "std": std,
            "sem": std / np.sqrt(len(x)) if len(x) > 1 else np.nan,
            "min": float(np.min(x)) if len(x) else np.nan,
            "p05": q[0],
            "p25": q[1],
            "p50": q[2],
            "p75": q[3],
            "p95": q[4],
            "max": float(np.max(x)) if len(x) else np.nan,
            "stable": int((results["kind"] == "stable").sum()),
            "below_range": int((results["kind"] == "unstable_below_range").sum()),
            "failed": int((results["kind"] == "error").sum()),
        }
    return pd.DataFrame(stats)


def sobol_indices(
    params: Sequence[Distribution],
    results,
    column: str = "critical_speed",
    seed: int | None = None,
):
    """First-order (S1) and total (ST) Sobol indices of ``column`` with their
    95 % bootstrap confidence half-widths, from a study of the
    :func:`~foldwing_rs.studies.saltelli` design of ``params``
    (``SALib.analyze.sobol.analyze``). Every sample must have the quantity:
    a failed, stable or below-range sample is a ValueError naming the
    samples (widen the speed range, or narrow the input ranges)."""
    from SALib.analyze import sobol as salib_sobol

    problem = salib_problem(params)
    y = results[column].to_numpy(dtype=float)
    missing = results.index[~np.isfinite(y)]
    if len(missing):
        raise ValueError(
            f"{column}: missing in {len(missing)} sample(s) (first {list(missing[:5])}); "
            "Sobol indices need every sample of the Saltelli design"
        )
    d = problem["num_vars"]
    if len(y) % (d + 2):
        raise ValueError(
            f"results: {len(y)} samples is not a Saltelli design of {d} parameters "
            f"(a multiple of d + 2 = {d + 2})"
        )
    si = salib_sobol.analyze(problem, y, calc_second_order=False, seed=seed)
    import pandas as pd

    return pd.DataFrame(
        {k: si[k] for k in ("S1", "S1_conf", "ST", "ST_conf")},
        index=pd.Index(problem["names"], name="parameter"),
    )
