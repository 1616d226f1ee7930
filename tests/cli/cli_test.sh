#!/usr/bin/env bash
# The fragkit command as a user runs it: a small case end to end, every --json output parsed,
# and bad input refused with its location and nothing written.
#   cli_test.sh FRAGKIT_BINARY
set -euo pipefail
F=$1
PY=/usr/bin/python3   # Debian's python (deps.md pitfall 6)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
passed=0
check() { passed=$((passed + 1)); echo "ok: $1"; }

cat > "$T/small.toml" <<'TOML'
name = "small"
[grain]
diameter = 0.02
height = 0.012
ball_diameter = 0.003
[[walls]]
kind = "plate"
angle_deg = 90
speed = 0.01
[[walls]]
kind = "plate"
angle_deg = 270
speed = 0.01
[run]
max_travel = 0.0015
settle_steps = 500
TOML

"$F" run "$T/small.toml" -o "$T/out" --json > "$T/run.json" 2> "$T/run.err"
$PY - "$T/run.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
for k in ["peak_load_N", "travel_at_peak_m", "broken_bonds_tensile", "broken_bonds_shear",
          "balls", "bonds", "steps", "wall_seconds"]:
    assert k in j, k
assert j["peak_load_N"] > 10 and j["balls"] > 100 and j["stop_reason"] == "load_drop", j
assert j["sum_order"] == "pair", j  # the one order of the sums; the history records it too
PY
[ -s "$T/out/run.h5" ] && [ -s "$T/out/summary.json" ]
grep -q "fragkit: loading" "$T/run.err"
check "run writes the history and a JSON summary"

"$F" fragments "$T/out/run.h5" --json > "$T/frag.json"
"$F" fragments "$T/out/run.h5" --csv > "$T/frag.csv"
$PY - "$T/frag.json" "$T/frag.csv" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert j["fragments_total"] >= 1 and abs(sum(f["mass_fraction"] for f in j["fragments"]) - 1) < 1e-9
rows = open(sys.argv[2]).read().strip().split("\n")
assert rows[0].startswith("id,balls,mass_kg") and len(rows) == j["fragments_total"] + 1
PY
check "fragments --json and --csv agree"

"$F" classify "$T/out/run.h5" --at peak --json --save-data "$T/modes/small" > "$T/cls.json"
"$F" classify "$T/out/run.h5" --json > "$T/cls_judge.json"
$PY - "$T/cls.json" "$T/cls_judge.json" "$T/modes" <<'PY'
import json, os, sys
j = json.load(open(sys.argv[1]))
labels = ['diametral', 'triangular', 'square', 'radial', 'peripheral', 'contact crushing', 'crushed', 'intact', 'unclassified']
assert j['label'] in labels and j['rule'] and j['instant'] == 'peak', j['label']
assert len(j['candidates']) == 3 and all(0 <= c['coverage'] <= 1 for c in j['candidates'])  # a chord, two radii
for t in j['traces']:
    assert t['coverage'] >= 0.7 and len(t['path_m']) >= 2 and t['length_m'] > 0
# The default instant is the judging one, named with the rule that picked it.
assert json.load(open(sys.argv[2]))['instant'].startswith('judge: ')
assert os.path.getsize(os.path.join(sys.argv[3], 'small.txt')) > 0
assert len(os.listdir(os.path.join(sys.argv[3], 'packings'))) == 1
PY
check "classify --json carries a label, its traces and the rule; --save-data writes the crack data"

"$F" render "$T/out/run.h5" --traces -o "$T/traces.png" > /dev/null
"$F" render "$T/out/run.h5" --map -o "$T/map.png" > /dev/null
[ -s "$T/traces.png" ] && [ -s "$T/map.png" ]
check "render --traces and --map write the classifier's view"

# A saved crack-data file classifies and draws as its history did, without the history.
"$F" classify "$T/modes/small.txt" --json > "$T/cls_saved.json"
$PY - "$T/cls.json" "$T/cls_saved.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for k in ('label', 'secondary', 'rule', 'bridged', 'broken_bonds', 'used_traces'):
    assert a[k] == b[k], (k, a[k], b[k])
assert [c['coverage'] for c in a['candidates']] == [c['coverage'] for c in b['candidates']]
assert b['instant'] == 'peak'
PY
"$F" render "$T/modes/small.txt" --traces -o "$T/traces_saved.png" > /dev/null && [ -s "$T/traces_saved.png" ]
set +e
"$F" classify "$T/modes/small.txt" --at end 2> "$T/saved_at.err"; rc1=$?
"$F" render "$T/modes/small.txt" -o "$T/x.png" 2> "$T/saved_render.err"; rc2=$?
set -e
[ $rc1 -eq 2 ] && grep -q "crack-data file, saved at one instant" "$T/saved_at.err"
[ $rc2 -eq 2 ] && grep -q "draws with --traces or --map" "$T/saved_render.err" && [ ! -e "$T/x.png" ]
check "classify and render --traces read a saved crack-data file; --at or a 3D view on one is refused"

"$F" criteria "$T/out/run.h5" --json | $PY -c "import json,sys; j=json.load(sys.stdin); assert j['coordination_number']==2; assert any(r['criterion'].startswith('Tsoungui') for r in j['criteria'])"
check "criteria --json"

# h5py reads the history with nothing but the documented names.
$PY - "$T/out/run.h5" <<'PY'
import h5py, sys
f = h5py.File(sys.argv[1], "r")
assert f.attrs["format"] == b"fragkit-history" and f.attrs["format_version"] == 3
n = f["balls/radius"].shape[0]
assert f["balls/x0"].shape == (n, 3) and f["series/wall_force"].shape[1] == 2
labels = [f["snapshots"][k].attrs["label"] for k in f["snapshots"]]
assert b"start" in labels and b"peak" in labels and b"end" in labels
PY
check "h5py reads the documented schema"

# Bad input: exit 2, the file:line:column and the key, and no output directory.
printf '[material]\nfriction = "high"\n[[walls]]\nkind = "plate"\nangle_deg = 90\n' > "$T/bad.toml"
set +e
"$F" run "$T/bad.toml" -o "$T/bad_out" 2> "$T/bad.err"; rc=$?
set -e
[ $rc -eq 2 ] && grep -q "bad.toml:2:12: key 'material.friction': expected a number" "$T/bad.err" && [ ! -e "$T/bad_out" ]
check "a bad case file stops before any work, with its location"

set +e
"$F" run "$T/small.toml" -o "$T/neg_out" --threads -3 2> "$T/neg.err"; rc=$?
set -e
[ $rc -eq 2 ] && grep -q -- "--threads: Value -3 not in range" "$T/neg.err" && [ ! -e "$T/neg_out" ]
check "a numeric option out of range exits 2 before any work"

set +e
"$F" fragments "$T/small.toml" 2> "$T/notah5.err"; rc=$?
set -e
[ $rc -eq 2 ] && grep -q "not an HDF5 file" "$T/notah5.err"
check "a file that is not a history is refused clearly"

# Other codes: pack --import/--export round trip, YADE and LAMMPS imports analysed and rendered.
DATA="$(dirname "$0")/../data"
"$F" pack --import "$DATA/yade/balls.txt" -o "$T/exported.txt" --json > "$T/imp1.json"
"$F" pack --import "$T/exported.txt" -o "$T/exported2.txt" --json > "$T/imp2.json"
cmp <(grep -v '^#' "$T/exported.txt") <(grep -v '^#' "$T/exported2.txt")
$PY - "$T/imp1.json" "$T/imp2.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert a["balls"] == b["balls"] == 267 and a["bonds"] == b["bonds"] > 0, (a, b)
PY
check "pack --import/--export: same balls, same bonds"

"$F" import yade "$DATA/yade/balls.txt" "$DATA/yade/cracks_sample.txt" -o "$T/yade.h5" \
    --interaction-factor 1.001 --contacts 90,270 --json > "$T/yade.json"
"$F" fragments "$T/yade.h5" --json > "$T/yade_frag.json"
$PY - "$T/yade.json" "$T/yade_frag.json" "$DATA/yade/yade_summary.json" <<'PY'
import json, sys
imp, frag, yade = (json.load(open(p)) for p in sys.argv[1:])
assert imp["bonds"] == yade["bonds"] and imp["broken_tensile"] == yade["broken_tensile"], (imp, yade)
assert imp["broken_shear"] == yade["broken_shear"], (imp, yade)
assert len(frag["fragments"]) == yade["fragments"], (frag["fragments"][:3], yade)
PY
"$F" render "$T/yade.h5" -o "$T/yade.png" > /dev/null
$PY -c "import sys; d=open(sys.argv[1],'rb').read(24); assert d[:8]==b'\x89PNG\r\n\x1a\n'" "$T/yade.png"
set +e
"$F" criteria "$T/yade.h5" 2> "$T/yade_crit.err"; rc=$?
set -e
[ $rc -eq 2 ] && grep -q "yade import: it has no wall forces" "$T/yade_crit.err"
check "import yade: counts match YADE's, renders, criteria refused clearly"

"$F" import lammps "$DATA/lammps/grain.data" "$DATA/lammps/broken.dump" -o "$T/lammps.h5" \
    --columns time,id1,id2,x,y,z --contacts 90,270 > /dev/null
"$F" classify "$T/lammps.h5" --json | $PY -c "import json,sys; j=json.load(sys.stdin); assert j['label']=='diametral' and j['broken_unspecified']==58, j['label']"
check "import lammps: the planted split classifies as diametral"

# Faults: SIGTERM stops cleanly (exit 143, a complete history); SIGKILL leaves a readable
# history, and --resume then gives bitwise the history of an uninterrupted run.
# The small case at a fifth of the speed (runs for seconds), checkpointing every 1000 steps.
sed 's/^name = "small"/name = "slow"/; s/^speed = 0.01$/speed = 0.002/' "$T/small.toml" > "$T/slow.toml"
printf '[output]\ncheckpoint_every = 1000\nsnapshot_every_travel = 0.0002\n' >> "$T/slow.toml"
SAME="$PY $(dirname "$0")/same_history.py"
"$F" run "$T/slow.toml" -o "$T/whole" --threads 1 > /dev/null 2>&1
[ ! -e "$T/whole/checkpoint.bin" ]   # a finished run leaves no checkpoint
wait_for_checkpoints() {  # until the run has written a few checkpoints
    for _ in $(seq 1 600); do
        [ -e "$1/checkpoint.bin" ] && [ "$($PY -c "import h5py;print(h5py.File('$1/run.h5','r')['series/step'].shape[0])" 2>/dev/null || echo 0)" -gt 100 ] && return 0
        sleep 0.05
    done
    return 1
}
"$F" run "$T/slow.toml" -o "$T/term" --threads 1 > /dev/null 2> "$T/term.err" &
pid=$!
wait_for_checkpoints "$T/term"
kill -TERM $pid
set +e; wait $pid; rc=$?; set -e
[ $rc -eq 143 ] && grep -q "interrupted by SIGTERM" "$T/term.err"
"$F" fragments "$T/term/run.h5" --at end > /dev/null
check "SIGTERM: exit 143, the history closed with its end snapshot"

"$F" run "$T/slow.toml" -o "$T/killed" --threads 1 > /dev/null 2>&1 &
pid=$!
wait_for_checkpoints "$T/killed"
kill -KILL $pid
set +e; wait $pid; rc=$?; set -e
[ $rc -eq 137 ]
"$F" fragments "$T/killed/run.h5" --at start > /dev/null   # readable up to its last flush
set +e; $SAME "$T/whole/run.h5" "$T/killed/run.h5" 2> /dev/null; rc=$?; set -e
[ $rc -eq 1 ]   # the comparison can fail: a killed history is not the whole one
"$F" run --resume "$T/killed" --threads 1 > /dev/null 2>&1
$SAME "$T/whole/run.h5" "$T/killed/run.h5"
"$F" run --resume "$T/term" --threads 1 > /dev/null 2>&1
$SAME "$T/whole/run.h5" "$T/term/run.h5"
check "SIGKILL then --resume (and SIGTERM then --resume): bitwise the uninterrupted history"

sed 's/^settle_steps = 500/settle_steps = 500\ndt = 1e-4/' "$T/slow.toml" > "$T/bigdt.toml"
set +e; "$F" run "$T/bigdt.toml" -o "$T/bigdt" 2> "$T/bigdt.err"; rc=$?; set -e
[ $rc -eq 2 ] && grep -q "bigdt.toml:18:6: key 'run.dt': 0.0001 s is above this specimen's stability estimate" "$T/bigdt.err" && [ ! -e "$T/bigdt" ]
check "a time step above the stability limit: exit 2, its location, no output"

sed 's/^settle_steps = 500/settle_steps = 500\nsafety_factor = 2.5/' "$T/slow.toml" > "$T/unstable.toml"
set +e; "$F" run "$T/unstable.toml" -o "$T/unstable" > /dev/null 2> "$T/unstable.err"; rc=$?; set -e
[ $rc -eq 1 ] && grep -q "unstable: the kinetic energy grew without bound" "$T/unstable.err"
"$F" fragments "$T/unstable/run.h5" > /dev/null   # the history is kept
check "an unstable run stops with the instability message and keeps its history"

echo "cli: $passed passed, 0 failed"
