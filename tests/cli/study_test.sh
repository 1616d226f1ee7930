#!/usr/bin/env bash
# fragkit study on a tiny set of small cases: the report's files and rows, the shared packing,
# and resuming (a second run does no work).
#   study_test.sh FRAGKIT_BINARY
set -euo pipefail
F=$1
PY=/usr/bin/python3
HERE=$(cd "$(dirname "$0")" && pwd)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
mkdir "$T/cases"
cat > "$T/cases/base.toml.in" <<'TOML'
[grain]
diameter = 0.02
height = 0.012
ball_diameter = 0.003
[run]
max_travel = 0.0015
settle_steps = 500
TOML
walls() { for a in "$@"; do printf '[[walls]]\nkind = "%s"\nangle_deg = %s\nspeed = 0.01\nfriction = %s\n' "$KIND" "$a" "${MU:-0.5}"; done; }
{ cat "$T/cases/base.toml.in"; KIND=plate walls 90 270; } > "$T/cases/diametral_plate.toml"
{ cat "$T/cases/base.toml.in"; KIND=linear walls 90 270; } > "$T/cases/diametral_linear.toml"
{ cat "$T/cases/base.toml.in"; KIND=plate walls 90 240 300; } > "$T/cases/three_alpha30_plate.toml"
# Frictionless cylinders 2 deg off the diameter: the grain slides out (the escape guard).
{ cat "$T/cases/base.toml.in"; KIND=cylinder MU=0 walls 90 272; } > "$T/cases/diametral_cylinder.toml"
rm "$T/cases/base.toml.in"

"$F" study "$T/cases" -o "$T/report" --seeds 1 --json > "$T/first.json" 2> "$T/first.err"
ls "$T/report/packings" | grep -c '^packing_.*\.txt$' | grep -qx 1   # one packing, shared by all three
for f in index.html results.csv results.json; do [ -s "$T/report/$f" ]; done
$PY - "$T/first.json" "$T/report" <<'PY'
import json, os, sys
j = json.load(open(sys.argv[1]))
names = sorted(c["case"] for c in j["cases"])
assert names == ["diametral_cylinder", "diametral_linear", "diametral_plate", "three_alpha30_plate"], names
assert j["failed"] == 0 and j["skipped"] == 0
case = {c["case"]: c for c in j["cases"]}
for c in j["cases"]:
    assert c["peak_load_N"] > 0 and c["crack_mode"], c
    assert c["judged_at"].startswith("judge: ") and c["crack_mode_detail"].startswith(c["crack_mode"]), c
    for f in ["run.h5", "summary.json", "crack_peak.png", "crack_judge.png", "traces.png"]:
        assert os.path.getsize(os.path.join(sys.argv[2], "cases", c["case"], f)) > 0, f
# How each run ended; the escape is no strength: not in the findings, not scored.
esc = case["diametral_cylinder"]
assert esc["stop_reason"] == "escaped" and esc["max_drift_before_drop_m"] > 0.02 * 0.02, esc
assert case["diametral_plate"]["stop_reason"] == "load_drop"
assert all(k["verdict"] in ("not scored", "n/a") for k in esc["criteria"]), esc["criteria"]
assert not any("cylinder" in f for f in j["findings"]), j["findings"]
# The calibration case supplies sigma_c: its Brazilian row is the reference, not a verdict.
brazil = {c["case"]: [k for k in c["criteria"] if k["criterion"] == "brazilian"][0] for c in j["cases"]}
assert brazil["diametral_plate"]["verdict"] == "reference", brazil
assert brazil["diametral_linear"]["verdict"] in ("agrees", "disagrees"), brazil
assert brazil["diametral_linear"]["predicted_load_N"] > 0
import csv
rows = list(csv.reader(open(os.path.join(sys.argv[2], "results.csv"))))
assert len(rows) == 5, rows
assert all(len(r) == len(rows[0]) for r in rows), rows  # fields with commas are quoted
for col in ["stop_reason", "drift_at_peak_mm", "brazilian_predicted_kN", "tsoungui_verdict", "crack_mode_detail", "judged_at"]:
    assert col in rows[0], rows[0]
html = open(os.path.join(sys.argv[2], "index.html")).read()
assert "Brazilian calibration" in html and "diametral: contact type" in html
assert "Left out of the chart and the findings: diametral_cylinder (escaped" in html
assert "Criteria: predicted against observed peak load" in html
assert os.path.getsize(os.path.join(sys.argv[2], "criteria_predicted_vs_observed.png")) > 0
assert "http" not in html  # self-contained: no network resources
assert any(f.startswith("chart_") for f in os.listdir(sys.argv[2]))
assert any("Under diametral loading" in f for f in j["findings"]), j["findings"]
PY
echo "ok: first study run"

before=$(stat -c %Y "$T/report/cases/diametral_plate/run.h5")
sleep 1
"$F" study "$T/cases" -o "$T/report" --seeds 1 --json > "$T/second.json" 2> "$T/second.err"
$PY -c "import json,sys; j=json.load(open('$T/second.json')); assert j['skipped']==4, j['skipped']"
[ "$(stat -c %Y "$T/report/cases/diametral_plate/run.h5")" = "$before" ]
grep -q "already finished, skipped" "$T/second.err"
echo "ok: the second run resumed and did no work"
# A damaged history is not a finished case: the next run redoes that case alone.
head -c 5000 "$T/report/cases/diametral_plate/run.h5" > "$T/cut.h5"
mv "$T/cut.h5" "$T/report/cases/diametral_plate/run.h5"
"$F" study "$T/cases" -o "$T/report" --seeds 1 --json > "$T/third.json" 2> "$T/third.err"
$PY -c "import json,sys; j=json.load(open('$T/third.json')); assert j['skipped']==3 and j['failed']==0, j"
grep -q "diametral_plate: running it again" "$T/third.err"
"$F" fragments "$T/report/cases/diametral_plate/run.h5" > /dev/null
echo "ok: a damaged history is run again"
# A case file edited since its run is not finished either: its old history is not its result.
sed -i 's/speed = 0.01/speed = 0.011/' "$T/cases/diametral_linear.toml"
"$F" study "$T/cases" -o "$T/report" --seeds 1 --json > "$T/fourth.json" 2> "$T/fourth.err"
$PY -c "import json,sys; j=json.load(open('$T/fourth.json')); assert j['skipped']==3 and j['failed']==0, j"
grep -q "diametral_linear: running it again: its case file has changed since it ran" "$T/fourth.err"
sed -i 's/speed = 0.011/speed = 0.01/' "$T/cases/diametral_linear.toml"
"$F" study "$T/cases" -o "$T/report" --seeds 1 --json > "$T/fifth.json" 2> "$T/fifth.err"
grep -q "diametral_linear: running it again: its case file has changed since it ran" "$T/fifth.err"
# Nor is a history that another fragkit version made: its results may differ from this one's.
$PY - "$T/report/cases/diametral_linear/run.h5" <<'PY'
import h5py, sys
with h5py.File(sys.argv[1], "r+") as f:
    f.attrs["fragkit_version"] = "0.4.0"
PY
"$F" study "$T/cases" -o "$T/report" --seeds 1 --json > "$T/sixth.json" 2> "$T/sixth.err"
grep -q "diametral_linear: running it again: it was made by fragkit 0.4.0" "$T/sixth.err"
echo "ok: a history of an edited case file or of another fragkit version is run again"
# Several packings per case, three by default: mean, spread and 95% interval per
# configuration, a Weibull fit of the peaks, and findings that name a step only where the
# intervals resolve it. A case that reads its packing from a file has one packing: it runs once.
mkdir "$T/one" && cp "$T/cases/diametral_plate.toml" "$T/cases/diametral_linear.toml" "$T/one/"
packing=$(ls "$T"/report/packings/packing_*.txt)
awk -v p="$packing" '{ print } /^\[grain\]$/ { print "packing = \"" p "\"" }' \
    "$T/cases/diametral_plate.toml" > "$T/one/from_file.toml"
"$F" study "$T/one" -o "$T/seeds" --json > "$T/seeds.json" 2> /dev/null
$PY - "$T/seeds.json" "$T/seeds" <<'PY'
import json, math, os, statistics, sys
j = json.load(open(sys.argv[1]))
assert j["seeds"] == 3, j["seeds"]
assert len(j["cases"]) == 7 and len({c["seed"] for c in j["cases"]}) == 3
ff = [c for c in j["cases"] if c["base"] == "from_file"]
assert [c["case"] for c in ff] == ["from_file"] and j["statistics"]["from_file"]["seeds"] == 1, ff
w = j["weibull"]["diametral_plate"]
assert w["modulus"] > 0 and w["sigma0_Pa"] > 0, w
assert os.path.getsize(os.path.join(sys.argv[2], "weibull_diametral_plate.png")) > 0
html = open(os.path.join(sys.argv[2], "index.html")).read()
assert "&plusmn;" in html and "Statistics over 3 packing seeds" in html
assert " [-" not in html  # intervals of quantities that cannot be negative are cut at zero
assert "7 runs (3 cases on 3 packings each, 1 of them on their packing file only)" in html
assert "the mean &plusmn; standard deviation over them; its other columns" in html
stats = {}
for base in ("diametral_plate", "diametral_linear"):
    runs = [c for c in j["cases"] if c["base"] == base]
    peaks = [c["peak_load_N"] / 1e3 for c in runs if c["broke"]]
    s = j["statistics"][base]
    assert s["seeds"] == 3 and s["broke"] == len(peaks) == s["peak_load_kN"]["n"], s
    m, sd = statistics.mean(peaks), statistics.stdev(peaks)
    half = 4.303 * sd / math.sqrt(3)  # t(0.975, 2)
    assert abs(s["peak_load_kN"]["mean"] - m) < 1e-12 and abs(s["peak_load_kN"]["sd"] - sd) < 1e-12
    assert abs(s["peak_load_kN"]["ci95_half_width"] - half) < 1e-9, (s, half)
    assert abs(sum(s["crack_mode_shares"].values()) - 1) < 1e-12
    stats[base] = (m, half)
(mp, hp), (ml, hl) = stats["diametral_plate"], stats["diametral_linear"]
finding = [f for f in j["findings"] if f.startswith("Under diametral loading")][0]
if abs(mp - ml) > hp + hl:
    assert " > " in finding and "not resolved" not in finding, finding
else:
    assert " ~ " in finding and "not resolved with 3 seeds" in finding, finding
PY
echo "ok: three seeds give intervals, a Weibull fit and findings that respect them"
# A run killed part way goes on from its last checkpoint when the study is rerun, and its
# history is bitwise the uninterrupted run's; from a damaged checkpoint it starts again.
mkdir "$T/ck"
sed 's/speed = 0.01/speed = 0.002/; s/^\[run\]$/[output]\ncheckpoint_every = 1000\n[run]/' \
    "$T/cases/diametral_plate.toml" > "$T/ck/slow_plate.toml"
"$F" study "$T/ck" -o "$T/ck_ref" --seeds 1 > /dev/null 2>&1
killed() {  # the study into $1, SIGKILLed once its run has written a checkpoint
  "$F" study "$T/ck" -o "$1" --seeds 1 > /dev/null 2>&1 &
  local job=$!
  for _ in $(seq 2000); do [ -e "$1/cases/slow_plate/checkpoint.bin" ] && break; sleep 0.005; done
  kill -KILL "$job"
  wait "$job" 2> /dev/null || true
  [ -e "$1/cases/slow_plate/checkpoint.bin" ] && [ ! -e "$1/cases/slow_plate/summary.json" ]
}
same_run() { $PY "$HERE/same_history.py" "$T/ck_ref/cases/slow_plate/run.h5" "$1/cases/slow_plate/run.h5" > /dev/null; }
killed "$T/ck_a"
"$F" study "$T/ck" -o "$T/ck_a" --seeds 1 > /dev/null 2> "$T/ck_a.err"
grep -q "slow_plate: going on from its checkpoint" "$T/ck_a.err"
same_run "$T/ck_a"
[ ! -e "$T/ck_a/cases/slow_plate/checkpoint.bin" ] && [ -s "$T/ck_a/cases/slow_plate/summary.json" ]
killed "$T/ck_b"
head -c 100 "$T/ck_b/cases/slow_plate/checkpoint.bin" > "$T/cut.bin"
mv "$T/cut.bin" "$T/ck_b/cases/slow_plate/checkpoint.bin"
"$F" study "$T/ck" -o "$T/ck_b" --seeds 1 > /dev/null 2> "$T/ck_b.err"
grep -q "slow_plate: cannot go on from its checkpoint (.*); running it from the start" "$T/ck_b.err"
same_run "$T/ck_b"
echo "ok: a killed run goes on from its checkpoint, bitwise; a damaged checkpoint starts it again"
echo "study: 5 passed, 0 failed"
