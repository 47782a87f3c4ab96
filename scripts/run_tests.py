#!/usr/bin/env python3
"""Run the Rust test executables of one `cargo test --no-run` build, two at
a time, both tiers (`--include-ignored`), as `cargo test` would run them one
after the other: each in its package's directory, with its output printed
whole when it finishes. Exit status 1 if any failed.

Usage: run_tests.py CARGO_JSON [JOBS]

CARGO_JSON holds the stdout of `cargo test --no-run --message-format=json…`:
its `compiler-artifact` messages with an executable and the test profile
are the test harnesses (unit tests of every library and binary, the
integration tests). Doc-tests are not among them (`cargo test --doc`).

Two at a time keep both cores of the CI machine busy while a binary waits
on its last long test, and leave cargo's build lock free for maturin.
"""

import json
import os
import pathlib
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

# The longest binaries first, so that the short ones fill in beside them.
FIRST = ("consistency", "validation", "fw_core", "fuzz_flags", "bounds", "cli")


def harnesses(path):
    """(target name, executable, package directory) of every test harness."""
    found = []
    with open(path, encoding="utf-8") as f:
        for line in f:
            if not line.startswith("{"):
                continue
            m = json.loads(line)
            if m.get("reason") != "compiler-artifact" or not m.get("executable"):
                continue
            if not m["profile"]["test"]:
                continue
            package = pathlib.Path(m["manifest_path"]).parent
            found.append((m["target"]["name"], m["executable"], package))
    rank = {name: k for k, name in enumerate(FIRST)}
    return sorted(found, key=lambda h: (rank.get(h[0], len(FIRST)), h[0]))


def run(harness):
    name, exe, package = harness
    env = dict(os.environ, CARGO_MANIFEST_DIR=str(package))
    start = time.monotonic()
    p = subprocess.run(
        [exe, "--include-ignored"],
        cwd=package,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    return name, exe, p.returncode, p.stdout, time.monotonic() - start


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    jobs = int(sys.argv[2]) if len(sys.argv) == 3 else 2
    todo = harnesses(sys.argv[1])
    if not todo:
        sys.exit(f"{sys.argv[1]}: no test executables in the cargo messages")
    failed = []
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        for name, exe, code, out, seconds in pool.map(run, todo):
            print(f"     Running {name} ({exe}): {seconds:.1f} s", flush=True)
            print(out, end="", flush=True)
            if code != 0:
                failed.append(name)
    if failed:
        print(f"error: test failures in {', '.join(failed)}", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
