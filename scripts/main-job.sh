#!/usr/bin/env bash
# Install, build, and run the main job: the reference Brazilian case (cases/brazilian.toml),
# then its summary, its fragments and crack mode at the judging instant (docs/crack-modes.md),
# crack images and load-displacement chart, the 3D viewer and the crack-growth film, all in
# out/brazilian/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
F=build/release/apps/fragkit
OUT=out/brazilian
"$F" run cases/brazilian.toml -o "$OUT"
"$F" fragments "$OUT/run.h5"
"$F" classify "$OUT/run.h5"
"$F" criteria "$OUT/run.h5"
"$F" render "$OUT/run.h5" -o "$OUT/crack_judge.png"
"$F" render "$OUT/run.h5" --traces -o "$OUT/traces.png"
"$F" render "$OUT/run.h5" --at peak --view oblique -o "$OUT/crack_peak_oblique.png"
"$F" plot "$OUT/run.h5" -o "$OUT/load_displacement.png" --csv "$OUT/load_displacement.csv"
"$F" view "$OUT/run.h5" -o "$OUT/view.html"
"$F" animate "$OUT/run.h5" -o "$OUT/crack.mp4"
echo "main job done: $OUT/ holds run.h5 (the history), summary.json, the pictures, view.html"
echo "(open it in a browser: the grain breaking in 3D) and crack.mp4 (the film)"
