#!/usr/bin/env bash
# The cross-code check against YADE (../shared/data/packings/yade_study.md): the study's
# configurations on the shared 7200-ball packing as YADE ran them (cases/peer/yade), and the
# side-by-side table in docs/peer-comparison.md:  bash scripts/peer-yade.sh
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=out/peer_yade
bash scripts/build.sh
build/release/apps/fragkit study cases/peer/yade -o "$OUT" --jobs 2
/usr/bin/python3 scripts/results_table.py peer "$OUT/results.csv" --into docs/peer-comparison.md \
    --marker yade-table
