#!/usr/bin/env bash
# The held-out packings of the crack-mode validation (docs/crack-modes.md): six study
# configurations on packing seeds 2 and 3, run as a study into out/seeds/report, then each
# run's crack data saved into tests/data/modes/ as seedS_CASE (labels.csv holds the labels by
# eye, read from `fragkit render --map` before classifying):  bash scripts/modes-seeds.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
F=build/release/apps/fragkit
CASES="diametral_linear diametral_plate eight_plate four90_plate three_alpha30_plate three_alpha45_linear"
mkdir -p out/seeds/cases
for s in 2 3; do
    for c in $CASES; do
        printf 'base = "../../../cases/study/%s.toml"\nname = "%s_seed%s"\n\n[grain]\nseed = %s\n' \
            "$c" "$c" "$s" "$s" > "out/seeds/cases/${c}_seed$s.toml"
    done
done
"$F" study out/seeds/cases -o out/seeds/report --jobs 2
for s in 2 3; do
    for c in $CASES; do
        "$F" classify "out/seeds/report/cases/${c}_seed$s/run.h5" --save-data "tests/data/modes/seed${s}_$c" > /dev/null
    done
done
