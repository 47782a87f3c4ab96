#!/usr/bin/env python3
"""Check that maturin's build of fw-py and `cargo test --workspace --exclude
fw-py` resolve every crate they share with the same features.

scripts/test.sh runs both builds into one target directory. A crate resolved
with different features in the two is compiled twice, and so is every crate
above it, up to fw-core (minutes). The workspace Cargo.toml lists the
dependencies that fw-py and fw-tests take only to unify features; this check
names the crate to add there when a dependency update breaks the unification.
Exit 0 when the two feature sets agree, 1 (with one line per crate) when not.
"""
import subprocess
import sys


def features(*selection):
    """{"name version": {feature lines}} of `cargo tree` for a package selection."""
    out = subprocess.run(
        ["cargo", "tree", "-e", "normal,build,dev", "--prefix", "none",
         "-f", "{p} [{f}]", *selection],
        check=True, capture_output=True, text=True,
    ).stdout
    table = {}
    for line in out.splitlines():
        words = line.replace(" (*)", "").split()
        if len(words) >= 2 and not words[1].startswith("["):
            table.setdefault(f"{words[0]} {words[1]}", set()).add(line.replace(" (*)", ""))
    return table


def main():
    python = features("-p", "fw-py")
    rest = features("--workspace", "--exclude", "fw-py")
    differ = sorted(k for k in python.keys() & rest.keys() if python[k] != rest[k])
    for key in differ:
        print(f"{key}: fw-py build {sorted(python[key])} ≠ workspace build {sorted(rest[key])}")
    if differ:
        print("add the crates above, with the union of their features, to the feature-unification "
              "dependencies in Cargo.toml (fw-py and fw-tests)")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
