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

"$F" classify "$T/out/run.h5" --at peak --json | $PY -c "import json,sys; j=json.load(sys.stdin); assert j['label'] in ['diametral','triangular','square','radial','peripheral','unclassified']; assert 'chord_coverage' in j"
check "classify --json carries a label and its evidence"

"$F" criteria "$T/out/run.h5" --json | $PY -c "import json,sys; j=json.load(sys.stdin); assert j['coordination_number']==2; assert any(r['criterion'].startswith('Tsoungui') for r in j['criteria'])"
check "criteria --json"

# h5py reads the history with nothing but the documented names.
$PY - "$T/out/run.h5" <<'PY'
import h5py, sys
f = h5py.File(sys.argv[1], "r")
assert f.attrs["format"] == b"fragkit-history" and f.attrs["format_version"] == 1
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

echo "cli: $passed passed, 0 failed"
