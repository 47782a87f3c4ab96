"""Wall time of the whole set of the paper's parametric studies.

Issue 7: Figs. 7-9, 12, 13, 15 of Tang & Dowell (2008), on the duke case,
with the parameter values of the example scripts (examples/fig*.py):
hinge stiffnesses 0.05-4 N m/rad, fold angles 0-85 deg by 5 deg, every flutter
study over the case's 141 speeds (5-40 m/s by 0.25). Each study runs in
parallel over its values (rayon); hinge-stiffness values share one
aerodynamic basis, every fold angle builds its own.

Run: ``python benches/paper_studies.py`` (one line per study, then the
total).
"""

from __future__ import annotations

import time

import numpy as np

import foldwing_rs as fw

FINE_K = np.round(np.concatenate([np.arange(0.05, 1.0, 0.05), np.arange(1.0, 4.01, 0.25)]), 4)
COARSE_K = np.round(np.concatenate([np.arange(0.05, 1.0, 0.1), np.arange(1.0, 4.01, 0.5)]), 4)
ANGLES = np.arange(0.0, 86.0, 5.0)

STUDIES = [
    ("Fig. 7a", "B.hinge.stiffness", FINE_K, "modes"),
    ("Fig. 7b", "C.hinge.stiffness", FINE_K, "modes"),
    ("Fig. 8a", "B.fold_angle", ANGLES, "modes"),
    ("Fig. 8b", "C.fold_angle", ANGLES, "modes"),
    ("Fig. 9", "B.hinge.stiffness", COARSE_K, "flutter"),
    ("Fig. 12", "C.hinge.stiffness", COARSE_K, "flutter"),
    ("Fig. 13", "B.fold_angle", ANGLES, "flutter"),
    ("Fig. 15", "C.fold_angle", ANGLES, "flutter"),
]


def main() -> None:
    case = fw.Case.duke()
    total = 0.0
    for name, key, values, quantity in STUDIES:
        t = time.perf_counter()
        res = fw.study(case, key, values, quantity=quantity)
        dt = time.perf_counter() - t
        total += dt
        extra = ""
        if quantity == "flutter":
            crit = res.critical_speed
            extra = f"  critical {np.nanmin(crit):.2f}-{np.nanmax(crit):.2f} m/s"
        print(f"{name:8s} {quantity:7s} {key:18s} {len(values):3d} values  {dt:6.2f} s{extra}")
    print(f"total {total:.1f} s")


if __name__ == "__main__":
    main()
