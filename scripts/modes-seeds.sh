#!/usr/bin/env bash
# The held-out packings of the crack-mode validation (docs/crack-modes.md): every study
# configuration on packing seeds 2 and 3, run as a study into out/seeds/report (about 35
# minutes on 2 cores), then each run's crack data saved into tests/data/modes/ as seedS_CASE
# (labels.csv holds the labels by eye, read from `fragkit render --map` before classifying):
#   bash scripts/modes-seeds.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
F=build/release/apps/fragkit
CASES="diametral_linear diametral_plate eight_plate four90_plate three_alpha30_plate three_alpha45_linear
       diametral_cylinder three_alpha20_plate three_alpha45_plate three_alpha60_plate
       three_alpha20_linear three_alpha30_linear three_alpha60_linear four90_linear"
mkdir -p out/seeds/cases
case_file() {  # CASE SEED
    printf 'base = "../../../cases/study/%s.toml"\nname = "%s_seed%s"\n\n[grain]\nseed = %s\n' \
        "$1" "$1" "$2" "$2" > "out/seeds/cases/$1_seed$2.toml"
}
for c in $CASES; do case_file "$c" 2; case_file "$c" 3; done
"$F" study out/seeds/cases -o out/seeds/report --jobs 2
for f in out/seeds/cases/*.toml; do
    n=$(basename "$f" .toml)                     # CASE_seedS
    "$F" classify "out/seeds/report/cases/$n/run.h5" --save-data "tests/data/modes/seed${n##*_seed}_${n%_seed*}" > /dev/null
done
