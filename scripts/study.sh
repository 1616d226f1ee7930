#!/usr/bin/env bash
# The reference study from scratch: every configuration of cases/study on packing seeds 1, 2
# and 3 (fragkit study's default; 42 runs, about 40 minutes on 2 cores). Its results.csv is kept
# as docs/results/study.csv and its statistics and findings as docs/results/study_statistics.json;
# the README's table and docs/seeds.md's table of every run are written from them:
#   bash scripts/study.sh [REPORT (default out/study)]
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/study}
bash scripts/build.sh
rm -rf "$OUT"
build/release/apps/fragkit study cases/study -o "$OUT" --jobs 2
mkdir -p docs/results
cp "$OUT/results.csv" docs/results/study.csv
/usr/bin/python3 - "$OUT/results.json" docs/results/study_statistics.json <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
keep = {k: j[k] for k in ("seeds", "statistics", "findings")}
open(sys.argv[2], "w").write(json.dumps(keep, indent=1, sort_keys=True) + "\n")
PY
T=scripts/results_table.py
/usr/bin/python3 $T seeds docs/results/study_statistics.json --runs docs/results/study.csv --into README.md --marker study-table
/usr/bin/python3 $T study docs/results/study.csv --into docs/seeds.md --marker runs-table
