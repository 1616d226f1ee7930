#!/usr/bin/env bash
# The held-out packings of the crack-mode validation (docs/crack-modes.md): every run of the
# reference study on packing seeds 2 and 3 (bash scripts/study.sh writes them to out/study),
# its crack data saved into tests/data/modes/ as seedS_CASE (labels.csv holds the labels by
# eye, read from `fragkit render --map` before classifying):
#   bash scripts/modes-seeds.sh [STUDY_REPORT (default out/study)]
set -euo pipefail
cd "$(dirname "$0")/.."
STUDY=${1:-out/study}
bash scripts/build.sh
F=build/release/apps/fragkit
n=0
for d in "$STUDY"/cases/*_seed[23]; do
    run=$(basename "$d")                          # CASE_seedS
    "$F" classify "$d/run.h5" --save-data "tests/data/modes/seed${run##*_seed}_${run%_seed*}" > /dev/null
    n=$((n + 1))
done
[ "$n" = 28 ] || { echo "modes-seeds: $n runs on seeds 2 and 3 in $STUDY/cases, not 28 (run bash scripts/study.sh)" >&2; exit 1; }
echo "modes-seeds: the crack data of $n runs saved in tests/data/modes/"
