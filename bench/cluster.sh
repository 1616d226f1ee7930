#!/usr/bin/env bash
# The small study of bench/cluster/ (3 configurations x 3 packing seeds, 30 mm grains) timed as
# one process (--jobs 2) and under mpirun at 1, 2 and 3 ranks, each from scratch; appends the
# wall times to bench/results/cluster.csv and prints them. Run with nothing else on the machine.
#   bash bench/cluster.sh [SEEDS]
set -euo pipefail
cd "$(dirname "$0")/.."
F=build/release/apps/fragkit
SEEDS=${1:-3}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1  # as root on this machine
commit=$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- . ':!bench/results' ':!README.md' ':!bench/README.md' ':!docs' || echo "+changes")  # a row measured on uncommitted code says so
machine="$(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | awk '{print $1, $2}')"
csv=bench/results/cluster.csv
[ -s "$csv" ] || echo "date,commit,machine,configuration,runs,wall_s,command" > "$csv"
time_it() {  # NAME COMMAND...
  local name=$1; shift
  local t0 t1
  t0=$(date +%s%N)
  "$@" > "$T/out.txt" 2> "$T/err.txt"
  t1=$(date +%s%N)
  local wall runs
  wall=$(( (t1 - t0) / 1000000 ))e-3
  runs=$(/usr/bin/python3 -c "import json; print(json.load(open('$T/report/results.json'))['runs'])")
  printf '%-28s %3d runs  %7.1f s\n' "$name" "$runs" "$wall"
  echo "$(date +%F),$commit,\"$machine\",\"$name\",$runs,$(printf %.1f "$wall"),\"$*\"" | sed "s|$T|OUT|g" >> "$csv"
  rm -rf "$T/report"
}
time_it "one process, --jobs 2" "$F" study bench/cluster -o "$T/report" --seeds "$SEEDS" --jobs 2
for n in 1 2 3; do
  time_it "mpirun -n $n" mpirun --oversubscribe -n "$n" "$F" study bench/cluster -o "$T/report" --seeds "$SEEDS"
done
