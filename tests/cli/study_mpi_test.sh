#!/usr/bin/env bash
# fragkit study over MPI (docs/cluster.md): `mpirun --oversubscribe -n 3` on a small study with
# two seeds gives every history bit for bit as the one-process study does, and the same
# results.csv; a job killed part way is finished by rerunning the same command, which redoes
# only what is missing, after a rank died.
#   study_mpi_test.sh FRAGKIT_BINARY
set -euo pipefail
F=$1
PY=/usr/bin/python3
HERE=$(cd "$(dirname "$0")" && pwd)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
# Open MPI refuses root unless told; the test machine runs as root.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
MPIRUN=(mpirun --oversubscribe -n 3)
mkdir "$T/cases"
base='[grain]
diameter = 0.02
height = 0.012
ball_diameter = 0.003
[run]
max_travel = 0.0015
settle_steps = 500'
walls() { for a in "$@"; do printf '[[walls]]\nkind = "%s"\nangle_deg = %s\nspeed = 0.01\n' "$KIND" "$a"; done; }
{ echo "$base"; KIND=plate walls 90 270; } > "$T/cases/diametral_plate.toml"
{ echo "$base"; KIND=linear walls 90 270; } > "$T/cases/diametral_linear.toml"
{ echo "$base"; KIND=plate walls 90 240 300; } > "$T/cases/three_alpha30_plate.toml"

"$F" study "$T/cases" -o "$T/one" --seeds 2 --jobs 2 > /dev/null 2> "$T/one.err"
"${MPIRUN[@]}" "$F" study "$T/cases" -o "$T/mpi" --seeds 2 > "$T/mpi.out" 2> "$T/mpi.err"
grep -q "^study: 6 runs (0 reused, 0 failed)" "$T/mpi.out"          # rank 0 alone reports
[ "$(grep -c '^study:' "$T/mpi.out")" = 1 ]
for r in 0 1 2; do grep -q "\[rank $r" "$T/mpi.err"; done          # every rank took work
[ "$(grep -c 'packed packing_' "$T/mpi.err")" = 2 ]                 # each seed's packing built once
same() {
  for d in "$T/one/cases/"*; do $PY "$HERE/same_history.py" "$d/run.h5" "$1/cases/$(basename "$d")/run.h5" > /dev/null; done
  cmp "$T/one/results.csv" "$1/results.csv"
}
same "$T/mpi"
$PY -c "import json,sys; j=json.load(open('$T/mpi/results.json')); assert (j['ranks'], j['runs'], j['failed']) == (3, 6, 0), j"
echo "ok: 3 ranks give the one-process study's histories and results"

# A dead rank: SIGKILL one rank's process once a run has finished. Open MPI then ends the
# whole job; the same command finishes it.
"${MPIRUN[@]}" "$F" study "$T/cases" -o "$T/killed" --seeds 2 > /dev/null 2> "$T/killed.err" &
job=$!
for _ in $(seq 600); do grep -q "done here" "$T/killed.err" 2>/dev/null && break; sleep 0.05; done
victim=$(pgrep -f "^$F study $T/cases -o $T/killed" | tail -1)
kill -KILL "$victim"
if wait "$job" 2> /dev/null; then echo "mpirun did not fail when a rank died" >&2; exit 1; fi
finished=$(grep -c "done here" "$T/killed.err" || true)
[ ! -e "$T/killed/results.csv" ]
"${MPIRUN[@]}" "$F" study "$T/cases" -o "$T/killed" --seeds 2 > "$T/resumed.out" 2> "$T/resumed.err"
reused=$(grep -c "already finished, skipped" "$T/resumed.err" || true)
ran=$(grep -c "load_drop\|max_travel\|escaped" "$T/resumed.err" || true)
# The runs finished before the kill are reused, the others (only they) run.
[ "$reused" -ge "$finished" ] && [ $((reused + ran)) = 6 ] && [ "$ran" -ge 1 ]
same "$T/killed"
echo "ok: after a rank died, rerunning finished the study ($reused runs reused, $ran run again)"
