#!/usr/bin/env bash
# Measures the README's performance figures on this machine and appends one row per figure to
# bench/results/figures.csv (date, commit, machine, benchmark, figure, value, unit, command,
# conditions), then rewrites the README's table from it. Run it with nothing else on the
# machine, after `bash scripts/build.sh` (about 5 minutes):  bash bench/record.sh [CONDITIONS]
set -euo pipefail
cd "$(dirname "$0")/.."
B=build/release
CONDITIONS=${1:-nothing else running}
CSV=bench/results/figures.csv
PACKING=../shared/data/packings/packing_D60_H60_seed1.txt
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
commit=$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- . ':!bench/results' ':!README.md' || echo "+changes")
machine="$(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p' | head -1)"
[ -s "$CSV" ] || echo "date,commit,machine,benchmark,figure,value,unit,command,conditions" > "$CSV"
row() {  # BENCHMARK FIGURE VALUE UNIT COMMAND
    printf '%s,%s,"%s","%s","%s",%s,%s,"%s","%s"\n' "$(date +%F)" "$commit" "$machine" "$1" "$2" "$3" "$4" "$5" \
        "$CONDITIONS" >> "$CSV"
}

# Whole-step throughput, 1 and 2 threads (medians over rounds that alternate the two).
cmd="$B/bench/fragkit_bench_step --steps 1000 --repeats 10 --packing $PACKING"
$cmd > "$T/step.txt"
for n in 1 2; do
    v=$(sed -n "s/^threads=$n  median.* \([0-9.]*\) M bond-steps\/s  (.*/\1/p" "$T/step.txt")
    row "step (reference packing, 7200 balls, 19348 bonds)" "$n thread(s)" "$v" "M bond-steps/s" "$cmd"
done

# The reference Brazilian run (packing included).
cmd="$B/apps/fragkit run cases/brazilian.toml -o OUT --json"
$B/apps/fragkit run cases/brazilian.toml -o "$T/brazilian" --json > "$T/run.json" 2> /dev/null
read -r wall pack < <(/usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(j['wall_seconds'], j['packing']['seconds'])" "$T/run.json")
row "reference Brazilian run (7200 balls, 2 threads)" "wall time" "$(printf %.0f "$wall")" s "$cmd"
row "reference Brazilian run (7200 balls, 2 threads)" "of which packing" "$(printf %.1f "$pack")" s "$cmd"

# A crack image, the history read included.
cmd="$B/apps/fragkit render OUT/run.h5 --at end -o crack.png"
v=$($B/apps/fragkit render "$T/brazilian/run.h5" --at end -o "$T/crack.png" | sed -n 's/.*, \([0-9.]*\) s)$/\1/p')
row "crack image (1200 x 1200, llvmpipe)" "wall time" "$v" s "$cmd"

# Fragments of a million-ball snapshot, and fragments + classification of the reference run.
cmd="$B/bench/fragkit_bench_analysis --repeats 3 --history OUT/run.h5"
$B/bench/fragkit_bench_analysis --repeats 3 --history "$T/brazilian/run.h5" > "$T/analysis.txt"
v=$(sed -n 's/.*fragments (without hulls): median \([0-9.]*\) s.*/\1/p' "$T/analysis.txt")
row "fragments of 1,000,000 balls and 2,970,000 bonds" "without hulls" "$v" s "$cmd"
v=$(sed -n 's/.*fragments (with hulls): median \([0-9.]*\) s.*/\1/p' "$T/analysis.txt")
row "fragments of 1,000,000 balls and 2,970,000 bonds" "with CGAL hulls" "$v" s "$cmd"
v=$(sed -n 's/^classification of .*: median \([0-9.]*\) s.*/\1/p' "$T/analysis.txt")
row "classification of the reference run" "at its end" "$v" s "$cmd"

# The test suite, after the build.
start=$(date +%s.%N)
ctest --preset release -j2 > /dev/null
v=$(/usr/bin/python3 -c "import sys; print(round(float(sys.argv[2]) - float(sys.argv[1])))" "$start" "$(date +%s.%N)")
row "test suite (ctest --preset release -j2)" "wall time" "$v" s "ctest --preset release -j2"

/usr/bin/python3 scripts/results_table.py perf "$CSV" --into README.md --marker perf-table
