"""Plots of study results (matplotlib): the distribution of the critical
speed (histogram and CDF), Sobol indices as bars, and the critical speed
over two varied keys as a map. Each returns its Figure."""

from __future__ import annotations

import numpy as np

from ..plot import _plt


def uf_distribution(results, column: str = "critical_speed", *, bins: int = 24, title=None):
    """Histogram (left) and empirical CDF (right) of the critical flutter
    speed U_f [m/s] over the samples that became unstable in the range."""
    plt = _plt()
    ok = results["kind"].isin(["flutter", "divergence"])
    x = np.sort(results.loc[ok, column].to_numpy(dtype=float))
    unit = "Hz" if "frequency" in column else "m/s"
    label = ("f_f" if "frequency" in column else "U_f") + f" [{unit}]"
    fig, (ah, ac) = plt.subplots(1, 2, figsize=(9.0, 3.6))
    ah.hist(x, bins=bins, color="tab:blue", edgecolor="white")
    ah.set_xlabel(label)
    ah.set_ylabel("samples")
    ac.step(x, np.arange(1, len(x) + 1) / len(x), where="post", color="tab:blue")
    ac.set_xlabel(label)
    ac.set_ylabel("P(critical ≤ x)")
    ac.set_ylim(0, 1)
    ac.grid(alpha=0.3)
    fig.suptitle(title or f"{len(x)} of {len(results)} samples unstable in the speed range")
    fig.tight_layout()
    return fig


def sobol_bars(indices, *, title=None):
    """First-order and total Sobol indices per parameter, with their 95 %
    confidence half-widths (a DataFrame from ``sobol_indices``)."""
    plt = _plt()
    names = list(indices.index)
    y = np.arange(len(names))
    fig, ax = plt.subplots(figsize=(7.5, 0.45 * len(names) + 1.4))
    h = 0.38
    ax.barh(y - h / 2, indices["S1"], h, xerr=indices["S1_conf"], label="first order S1")
    ax.barh(y + h / 2, indices["ST"], h, xerr=indices["ST_conf"], label="total ST")
    ax.set_yticks(y, names)
    ax.invert_yaxis()
    ax.axvline(0, color="k", lw=0.6)
    ax.set_xlabel("Sobol index of U_f")
    ax.legend(loc="lower right")
    ax.set_title(title or "Sobol indices")
    fig.tight_layout()
    return fig


def uf_map(results, x: str, y: str, column: str = "critical_speed", *, title=None):
    """The critical speed over two varied parameters ``x`` and ``y``: filled
    contours on a full grid, coloured points otherwise; samples without an
    instability in the range (stable, failed) are marked ×."""
    plt = _plt()
    ok = np.isfinite(results[column].to_numpy(dtype=float))
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    xs, ys = results[x].to_numpy(float), results[y].to_numpy(float)
    z = results[column].to_numpy(float)
    ux, uy = np.unique(xs), np.unique(ys)
    if len(ux) * len(uy) == len(results) and ok.all() and len(ux) > 1 and len(uy) > 1:
        grid = results.pivot_table(index=y, columns=x, values=column)
        m = ax.contourf(grid.columns, grid.index, grid.to_numpy(), levels=14, cmap="viridis")
        ax.plot(xs, ys, "k.", ms=2)
    else:
        m = ax.scatter(xs[ok], ys[ok], c=z[ok], cmap="viridis", s=18)
    if (~ok).any():
        ax.plot(xs[~ok], ys[~ok], "x", color="tab:red", label="no instability / failed")
        ax.legend(loc="best")
    fig.colorbar(m, ax=ax, label=column.replace("_", " ") + (" [Hz]" if "freq" in column else " [m/s]"))
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.set_title(title or f"{column} over {x} and {y}")
    fig.tight_layout()
    return fig
