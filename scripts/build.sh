#!/usr/bin/env bash
# Configure and build the release preset into build/release (kept between runs).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
