#!/usr/bin/env bash
# The crack-mode validation's confusion matrix (tests/data/modes/, docs/crack-modes.md) from
# the test that checks it:  bash scripts/modes-table.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
T=$(mktemp)
trap 'rm -f "$T"' EXIT
build/release/tests/fragkit_tests --gtest_filter='Modes.TheLabelledRealRunsAreNamedAsAPersonNamesThem' > "$T" || true
/usr/bin/python3 scripts/results_table.py modes "$T" --into docs/crack-modes.md --marker modes-table
