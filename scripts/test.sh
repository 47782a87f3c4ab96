#!/usr/bin/env bash
# Every test of foldwing, Rust and Python, as a newcomer and CI run them.
# Creates its own virtualenv (.venv) and installs maturin, numpy, pytest and
# matplotlib into it; builds the Python module with maturin; runs pytest.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== formatting and lints"
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --quiet -- -D warnings

echo "== Rust tests (release: the numerical validation is heavy)"
cargo test --release --workspace --exclude fw-py
cargo bench --workspace --no-run --quiet

echo "== Python package"
PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
.venv/bin/python -m pip install --quiet --upgrade pip
.venv/bin/python -m pip install --quiet "maturin>=1.7,<2" "numpy>=1.26" "pytest>=8" "matplotlib>=3.8"
# A separate target dir: pyo3 and the cargo tests would otherwise rebuild
# each other's artefacts (different environments).
VIRTUAL_ENV="$PWD/.venv" PATH="$PWD/.venv/bin:$PATH" CARGO_TARGET_DIR="$PWD/target/python" \
  .venv/bin/maturin develop --release --quiet
echo "== Python tests"
MPLBACKEND=Agg .venv/bin/python -m pytest tests/python -q
# The scipy comparison and the paper-studies timing (benches/*.py) are
# benchmarks, run by hand;
# here only checked to compile.
.venv/bin/python -m py_compile benches/compare_scipy.py benches/paper_studies.py
