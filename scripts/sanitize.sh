#!/usr/bin/env bash
# The test suite on an AddressSanitizer + UndefinedBehaviorSanitizer build (preset
# `sanitize`, docs/reliability.md): every unit test except the rendering ones and two long
# repeats named below. Any sanitizer report fails the test that raised it.
# CI (.ci/run) runs this after the README's test command.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake --preset sanitize > /dev/null
cmake --build --preset sanitize --target fragkit_tests
# Everything the build has (no rendering: see the preset) except two long repeats of paths
# other Run tests cover: the calibration's five runs and the half-speed rerun.
ctest --preset sanitize -j2 -E "Calibrate.RadiusMultiplierRecoversAKnownPeak|Run.HalvingTheWallSpeed"
