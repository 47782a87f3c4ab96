"""foldwing's fast sweep against the plain per-speed loop of a peer tool.

Issue 7: the same Eq. (20) state-space matrices, exported with
``foldwing_rs.state_space``, eigen-solved per airspeed with
``scipy.linalg.eig`` in a plain loop (what a user of SHARPy-like tools does:
one dense generalized eigenproblem of the n_Gamma + 2R pencil per speed),
against ``foldwing_rs.sweep`` on the same case and speed grid, measured side
by side in one run.

Timed:
- scipy: only the eigen-solves (the export is not timed), then the
  critical flutter speed from the sampled roots: the lowest grid interval
  where the largest damping of the oscillatory roots changes sign, located
  by linear interpolation (what a user of the loop would do);
- foldwing: ``foldwing_rs.sweep(case)`` end to end from the case file
  (structure, lattice, reduction, tracking, refinement to 0.01 m/s, checks).

Run (needs scipy: ``pip install scipy``)::

    python benches/compare_scipy.py            # the duke case, its 141 speeds
    python benches/compare_scipy.py --every 4  # every 4th speed (quicker)

The flutter speeds agree to the scipy loop's interpolation error on its grid.
"""

from __future__ import annotations

import argparse
import time
import tomllib

import numpy as np
import scipy.linalg

import foldwing_rs as fw


def scipy_roots(ss: fw.StateSpace) -> np.ndarray:
    """Continuous roots lambda = ln(z)/dt [1/s] of (z lhs + rhs) y = 0, Im >= 0."""
    z = scipy.linalg.eig(-ss.rhs, ss.lhs, right=False)
    z = z[np.isfinite(z) & (np.abs(z) > 1e-12)]
    lam = np.log(z.astype(complex)) / ss.dt
    return lam[lam.imag > 0.0]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--every", type=int, default=1, help="use every k-th speed of the grid")
    args = ap.parse_args()

    case = fw.Case.duke()
    start, stop, step = tomllib.loads(case.to_toml())["flow"]["speeds"]
    speeds = np.round(np.arange(start, stop + 0.5 * step, step), 10)[:: args.every]

    t = time.perf_counter()
    pencils = [fw.state_space(case, float(u)) for u in speeds]
    t_export = time.perf_counter() - t
    n = pencils[0].lhs.shape[0]

    t = time.perf_counter()
    gmax = []
    for ss in pencils:
        lam = scipy_roots(ss)
        gmax.append(lam.real.max())
    t_scipy = time.perf_counter() - t
    gmax = np.asarray(gmax)
    k = int(np.argmax(gmax > 0.0)) if np.any(gmax > 0.0) else None
    if k is None or k == 0:
        u_scipy = float("nan")
    else:
        u0, u1, g0, g1 = speeds[k - 1], speeds[k], gmax[k - 1], gmax[k]
        u_scipy = float(u0 - g0 * (u1 - u0) / (g1 - g0))

    t = time.perf_counter()
    res = fw.sweep(case, speeds)
    t_fw = time.perf_counter() - t
    crit = res.critical

    print(f"duke case, {len(speeds)} speeds {speeds[0]:.2f}-{speeds[-1]:.2f} m/s, pencil {n} x {n}")
    print(f"export (state_space per speed, not timed below): {t_export:.1f} s")
    print(f"scipy.linalg.eig loop:  {t_scipy:8.2f} s  ({t_scipy / len(speeds) * 1e3:.0f} ms/speed)"
          f"  critical flutter {u_scipy:.3f} m/s (grid interpolation)")
    print(f"foldwing_rs.sweep:      {t_fw:8.2f} s  end to end"
          f"  critical {crit['kind'] if crit else None} {crit['speed'] if crit else float('nan'):.4f} m/s")
    print(f"ratio: {t_scipy / t_fw:.0f}x")
    if crit is not None and np.isfinite(u_scipy):
        step = float(np.max(np.diff(speeds)))
        print(f"|difference| {abs(crit['speed'] - u_scipy):.4f} m/s (grid step {step:.2f} m/s)")


if __name__ == "__main__":
    main()
