#!/usr/bin/env bash
# The reference study over three packing seeds (every configuration on seeds 1, 2 and 3: 42
# runs, about 40 minutes on 2 cores from scratch), and docs/seeds.md's table of each
# configuration's mean, spread and 95% interval, with the findings the intervals allow:
#   bash scripts/study-seeds.sh [REPORT (default out/study3)]
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/study3}
bash scripts/build.sh
build/release/apps/fragkit study cases/study -o "$OUT" --seeds 3 --jobs 2
/usr/bin/python3 scripts/results_table.py seeds "$OUT/results.json" --into docs/seeds.md --marker seeds-table
