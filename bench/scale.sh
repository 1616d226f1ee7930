#!/usr/bin/env bash
# The scale benchmark (bench/scale_bench.cpp): grains of the reference 3 mm balls in cylinders of
# diameter = height = 60, 120, 240 and 312 mm (about 7.2k, 58k, 460k and 1M balls), one process
# each; appends the figures to bench/results/scale.csv and prints them. Packings are kept in
# build/scale-packings/ and reused by a rerun (their packing time is the one measured when they
# were built). Run with nothing else on the machine.
#   bash bench/scale.sh [--lattice] [DIAMETERS_MM...]
# --lattice: FCC lattices of the same balls instead of packings (fragkit_bench_scale --lattice).
set -euo pipefail
cd "$(dirname "$0")/.."
B=build/release/bench/fragkit_bench_scale
lattice=""
if [ "${1:-}" = "--lattice" ]; then lattice=" --lattice"; shift; fi
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(60 120 240 312)
commit=$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- . ':!bench/results' ':!README.md' ':!bench/README.md' ':!docs' || echo "+changes")  # a row measured on uncommitted code says so
machine="$(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | awk '{print $1, $2}')"
csv=bench/results/scale.csv
cols="grain balls bonds diameter_mm packing_s packing_cycles packing_settled packing_cached bonding_s peak_rss_bytes_per_ball ball_steps_per_s_per_core_1t ball_steps_per_s_per_core_2t bond_steps_per_s_per_core_1t bond_steps_per_s_per_core_2t history_bytes_per_snapshot snapshot_write_s snapshot_carry_s history_bytes_specimen"
[ -s "$csv" ] || echo "date,commit,machine,$(echo $cols | tr ' ' ','),command" > "$csv"
for d in "${sizes[@]}"; do
  D=$(awk "BEGIN{print $d/1000}")
  # Steps for about 1.5 s a timing at the reference grain's rate (7200 balls at 60 mm).
  steps=$(awk "BEGIN{s=int(4000*216000/($d*$d*$d)); print (s<20?20:s)}")
  cmd="$B --diameter $D --steps $steps --repeats 3 --cache build/scale-packings$lattice"
  echo "fragkit scale: $cmd" >&2
  line=$($cmd)
  echo "$line"
  row="$(date +%F),$commit,\"$machine\""
  for c in $cols; do row="$row,$(echo "$line" | tr ' ' '\n' | grep "^$c=" | cut -d= -f2)"; done
  echo "$row,\"$cmd\"" >> "$csv"
done
