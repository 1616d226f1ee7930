#!/usr/bin/env bash
# The reference study from scratch (cases/study, one packing shared) and the README's table
# regenerated from its results.csv:  bash scripts/study.sh [REPORT (default out/study)]
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/study}
bash scripts/build.sh
rm -rf "$OUT"
build/release/apps/fragkit study cases/study -o "$OUT" --jobs 2
/usr/bin/python3 scripts/results_table.py study "$OUT/results.csv" --into README.md --marker study-table
