"""Identical results of two `fw` binaries (issue 20): the JSON of `fw sweep`
and `fw study` on the duke case, two fold-angle variants, a K_A study, the
divergent or unstable-below-range cases of issue 16 and a near-rigid hinge,
every number compared to |a − b| ≤ tol · max(1, |a|) (tol = 1e-10 by
default).

The speeds, every branch root (damping Re λ [1/s], frequency [Hz]) at
every grid speed, the flutter points, divergence and critical point must
agree; the evaluation count (continuation steps, a cost) is printed, not
compared. Exit 1 on a difference beyond the tolerance.

Run: ``python3 benches/compare_results.py BEFORE_FW AFTER_FW [--tol 1e-10]``
(e.g. a copy of the release binary built before a change, against
``target/release/fw``).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

RUNS = [
    ("duke", ["sweep", "--json"]),
    ("theta_C = 30 deg", ["sweep", "--json", "--set", "C.fold_angle=30"]),
    ("theta_C = 60 deg", ["sweep", "--json", "--set", "C.fold_angle=60"]),
    ("K_A study", ["study", "--json", "--vary", "B.hinge.stiffness=0.1:0.4:0.1"]),
    # Divergent or unstable below the range (issue 16): a free hinge (a
    # static root at z = 1), a near-vertical fold, a dense fluid.
    ("K_B = 0", ["sweep", "--json", "--set", "B.hinge.stiffness=0"]),
    ("theta_B = 89.99 deg", ["sweep", "--json", "--set", "B.fold_angle=89.99"]),
    ("rho = 1e3 kg/m^3", ["sweep", "--json", "--set", "flow.density=1e3"]),
    ("K_A = 1e9 (near rigid)", ["sweep", "--json", "--set", "B.hinge.stiffness=1e9"]),
]
NOT_COMPARED = {"evaluations"}


def run(fw: str, args: list[str]) -> dict:
    out = subprocess.run([fw, *args], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def differences(a, b, path: str, tol: float, out: list, worst: list) -> None:
    """Collect (path, a, b) where a and b differ beyond tol; worst[0] is the
    largest scaled difference seen."""
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k in NOT_COMPARED:
                continue
            if k not in a or k not in b:
                out.append((f"{path}.{k}", a.get(k), b.get(k)))
                continue
            differences(a[k], b[k], f"{path}.{k}", tol, out, worst)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append((f"{path} (length)", len(a), len(b)))
            return
        for i, (x, y) in enumerate(zip(a, b)):
            differences(x, y, f"{path}[{i}]", tol, out, worst)
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        d = abs(a - b) / max(1.0, abs(a))
        worst[0] = max(worst[0], d)
        if d > tol:
            out.append((path, a, b))
    elif a != b:
        out.append((path, a, b))


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("before")
    p.add_argument("after")
    p.add_argument("--tol", type=float, default=1e-10)
    args = p.parse_args()
    failed = False
    for name, cmd in RUNS:
        a, b = run(args.before, cmd), run(args.after, cmd)
        diffs: list = []
        worst = [0.0]
        differences(a, b, "", args.tol, diffs, worst)
        crit = lambda r: r.get("critical") if "critical" in r else None  # noqa: E731
        evals = f"evaluations {a.get('evaluations')} -> {b.get('evaluations')}" if "evaluations" in a else ""
        print(f"{name:24s} largest scaled difference {worst[0]:.2e}  {evals}")
        if name != "K_A study":
            print(f"{'':24s} critical before {crit(a)}\n{'':24s} critical after  {crit(b)}")
        for d in diffs[:10]:
            print(f"  DIFFERS {d[0]}: {d[1]} vs {d[2]}")
        failed |= bool(diffs)
    print("identical to the tolerance" if not failed else "DIFFERENT")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
