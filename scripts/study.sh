#!/usr/bin/env bash
# The reference study from scratch (cases/study, one packing shared); its results.csv is kept
# as docs/results/study.csv and the README's table regenerated from it:
#   bash scripts/study.sh [REPORT (default out/study)]
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/study}
bash scripts/build.sh
rm -rf "$OUT"
build/release/apps/fragkit study cases/study -o "$OUT" --jobs 2
mkdir -p docs/results
cp "$OUT/results.csv" docs/results/study.csv
/usr/bin/python3 scripts/results_table.py study docs/results/study.csv --into README.md --marker study-table
