#!/usr/bin/env bash
# Every test of foldwing, Rust and Python, both tiers, as a newcomer and CI
# run them:
#   default tier    `cargo test` and `pytest` (minutes);
#   validation tier the heavy references (dense full-order sweeps, the OSU
#                   plate, the typical section, Table 1 and the flutter
#                   correlation): `#[ignore = "validation tier"]` in Rust,
#                   `@pytest.mark.validation` in Python.
# Creates its own virtualenv (.venv) and installs maturin, numpy, pytest and
# matplotlib into it (and the studies extra: dask[distributed], pandas,
# SALib, scipy; and h5py of the nastran extra); builds the Python module with
# maturin and runs the pytest suite.
#
# One optimised build serves everything (the build is most of the time on a
# 2-core machine):
# - the lints run inside that build: clippy-driver compiles the workspace's
#   own crates (RUSTC_WORKSPACE_WRAPPER), with `-D warnings` (CLIPPY_ARGS, the
#   variable `cargo clippy -- -D warnings` sets), so there is no separate
#   `cargo clippy` check build of every dependency;
# - maturin's build of fw-py reuses the release artifacts of the tests:
#   scripts/features.py checks that both builds resolve the crates they share
#   with the same features;
# - the Python packages download while Rust compiles;
# - the Rust test executables run two at a time (scripts/run_tests.py), and
#   the Python module builds and its tests run beside them.
set -euo pipefail
cd "$(dirname "$0")/.."

PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
# pyo3 reads the interpreter from PYO3_PYTHON; the same value for every
# cargo call keeps its build script from re-running between them.
export PYO3_PYTHON="$PWD/.venv/bin/python"

pip_log=.venv/test-sh-pip.log
(
  set -e
  .venv/bin/python -m pip install --quiet --upgrade pip
  .venv/bin/python -m pip install --quiet "maturin>=1.7,<2" "numpy>=1.26" "pytest>=8" "matplotlib>=3.8"
  # The studies extra (foldwing_rs.studies, pyproject.toml): pandas, SciPy, SALib, dask[distributed].
  .venv/bin/python -m pip install --quiet "dask[distributed]>=2024.8" "pandas>=2.1" "SALib>=1.5" "scipy>=1.11"
  # The part of the nastran extra the tests use: h5py (foldwing_rs.io.from_msc_h5).
  # pyNastran (from_op2) is left out: it pins numpy < 2, which would downgrade
  # the numpy every other test runs on.
  .venv/bin/python -m pip install --quiet "h5py>=3.8"
) >"$pip_log" 2>&1 &
pip_job=$!

echo "== formatting, feature unification"
cargo fmt --all -- --check
"$PY" scripts/features.py

echo "== Rust build with lints (clippy -D warnings), then tests, both tiers (release: the numerical validation is heavy)"
export RUSTC_WORKSPACE_WRAPPER=clippy-driver
export CLIPPY_ARGS="-D__CLIPPY_HACKERY__warnings__CLIPPY_HACKERY__"
mkdir -p target
cargo test --release --workspace --exclude fw-py --no-run --quiet \
  --message-format=json-render-diagnostics >target/test-executables.json
# The same package set as the tests (fw-py has no benches): the features
# unify the same way, so the release artifacts are reused, not rebuilt.
cargo bench --workspace --exclude fw-py --no-run --quiet
cargo test --release --workspace --exclude fw-py --doc --quiet

# The Python module and its tests run beside the Rust tests: maturin's
# build of fw-py is the only cargo call from here on, and the Rust test
# executables run directly (scripts/run_tests.py), two at a time.
if ! wait "$pip_job"; then
  cat "$pip_log"
  exit 1
fi
py_log=target/python-tests.log
(
  set -e
  echo "== Python package"
  VIRTUAL_ENV="$PWD/.venv" PATH="$PWD/.venv/bin:$PATH" .venv/bin/maturin develop --release --quiet
  echo "== Python tests, both tiers"
  MPLBACKEND=Agg .venv/bin/python -m pytest tests/python -q -m "validation or not validation"
  # The scipy comparison and the paper-studies timing (benches/*.py) are
  # benchmarks, run by hand; here only checked to compile.
  .venv/bin/python -m py_compile benches/compare_scipy.py benches/paper_studies.py \
    benches/studies_throughput.py benches/compare_results.py
) >"$py_log" 2>&1 &
py_job=$!

echo "== Rust tests, both tiers"
rust_status=0
"$PY" scripts/run_tests.py target/test-executables.json || rust_status=$?
py_status=0
wait "$py_job" || py_status=$?
cat "$py_log"
if [ "$rust_status" -ne 0 ] || [ "$py_status" -ne 0 ]; then
  echo "error: Rust tests exit $rust_status, Python exit $py_status" >&2
  exit 1
fi
