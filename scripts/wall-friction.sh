#!/usr/bin/env bash
# The study's sensitivity to ball-wall friction (docs/wall-friction.md): five configurations
# at wall friction 0 and 0.25, everything else as in cases/study/; the mu = 0.5 rows are the
# study's own runs on the same packing (seed 1), read from its results.csv.
#   bash scripts/wall-friction.sh [STUDY_REPORT (default out/study)]
# Writes out/friction/{cases,report}/ and the table in docs/wall-friction.md.
set -euo pipefail
cd "$(dirname "$0")/.."
STUDY=${1:-out/study}
F=build/release/apps/fragkit
OUT=out/friction
mkdir -p "$OUT/cases"
/usr/bin/python3 - "$OUT/cases" <<'PY'
import os, sys, tomllib
out = sys.argv[1]
for case in ["diametral_cylinder", "diametral_linear", "three_alpha60_plate", "four90_plate",
             "eight_plate"]:
    src = os.path.join("cases/study", case + ".toml")
    walls = tomllib.load(open(src, "rb"))["walls"]
    for mu in ("0", "0.25"):
        text = [f"# {case} with every wall's friction {mu} (scripts/wall-friction.sh)",
                f'base = "{os.path.relpath(src, out)}"', f'name = "{case}_mu{mu}"']
        for w in walls:
            text.append("\n[[walls]]")
            text += [f"{k} = {v!r}".replace("'", '"') for k, v in w.items() if k != "friction"]
            text.append(f"friction = {mu}")
        open(os.path.join(out, f"{case}_mu{mu}.toml"), "w").write("\n".join(text) + "\n")
PY
"$F" study "$OUT/cases" -o "$OUT/report" --seeds 1 --jobs 2
/usr/bin/python3 scripts/results_table.py friction "$OUT" --study "$STUDY/results.csv" \
    --into docs/wall-friction.md --marker friction-table
