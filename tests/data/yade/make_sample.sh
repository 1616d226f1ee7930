#!/usr/bin/env bash
# Regenerate the YADE sample (run from the repository root, after scripts/build.sh):
#   apt-get install -y --no-install-recommends yade     # Debian 12: YADE 2023.02a
#   bash tests/data/yade/make_sample.sh
# 1. fragkit packs the small grain of grain.toml (267 balls); 2. YADE loads that ball list
# between two plates with JCFpm (run_jcfpm.py) and records every crack. The files it leaves
# here are what tests/run/interop_test.cpp imports; yade_summary.json is YADE's own count.
set -euo pipefail
D=tests/data/yade
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
build/release/apps/fragkit pack "$D/grain.toml" -o "$T/packed.txt"
(cd "$T" && yade -n -x "$OLDPWD/$D/run_jcfpm.py" packed.txt "$T" > yade.log 2>&1)
cp "$T/balls.txt" "$T/cracks_sample.txt" "$T/yade_summary.json" "$D/"
