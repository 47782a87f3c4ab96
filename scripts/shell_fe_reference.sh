#!/usr/bin/env bash
# Regenerate the CalculiX shell-FE reference of the duke wing
# (tests/data/shell_fe_duke): installs CalculiX from Debian's packages if
# missing, then runs the generator (≈ 30 min on one core, ≈ 5 GB peak).
# The tests compare against the committed reference.json and do not need it.
set -euo pipefail
cd "$(dirname "$0")/../tests/data/shell_fe_duke"
if ! command -v ccx >/dev/null 2>&1; then
  apt-get install -y calculix-ccx
fi
export FW="${FW:-$(cd ../../.. && pwd)/target/release/fw}"
python3 generate.py "$@"
