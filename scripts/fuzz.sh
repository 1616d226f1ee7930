#!/usr/bin/env bash
# Build the libFuzzer targets with clang and run each for a bounded time (docs/reliability.md).
#   bash scripts/fuzz.sh [SECONDS_PER_TARGET]      (default 60)
# New inputs go to build/fuzz/corpus/TARGET (the seed corpus in tests/fuzz/corpus is only
# read); crashes are written to build/fuzz/crash-* and stop the script with exit 1.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-60}
bash scripts/deps.sh
if ! command -v clang++ > /dev/null || [ ! -e /usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.fuzzer-x86_64.a ]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends clang libclang-rt-dev libomp-dev
fi
cmake -S . -B build/fuzz -DFRAGKIT_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ > /dev/null
cmake --build build/fuzz -j2
# The suppression names H5F_open, which only a full stack shows: HDF5 is built without frame
# pointers, so the fast unwinder stops inside it.
export LSAN_OPTIONS="suppressions=$PWD/tests/fuzz/lsan.supp"
# allocator_may_return_null: a corrupted size can make HDF5 ask malloc for terabytes; glibc
# then returns NULL, which HDF5 checks (a clean error), and ASan must do the same.
export ASAN_OPTIONS="fast_unwind_on_malloc=0:allocator_may_return_null=1"
# Every crash found so far, first: each must now run clean.
for f in tests/fuzz/regressions/*; do
    case "$(basename "$f")" in case-*) t=case ;; history-*) t=history ;; *) continue ;; esac
    build/fuzz/tests/fuzz/fuzz_$t "$f" > /dev/null 2>&1 || { echo "regression $f fails again"; exit 1; }
done
for target in case history; do
    mkdir -p "build/fuzz/corpus/$target"
    echo "fuzz_$target: ${SECONDS_EACH} s"
    (cd build/fuzz && ./tests/fuzz/fuzz_$target "corpus/$target" "../../tests/fuzz/corpus/$target" \
        -max_total_time="$SECONDS_EACH" -max_len=65536 -timeout=10 -rss_limit_mb=4096 \
        -print_final_stats=1 2>&1 | tee "fuzz_$target.log" | grep -E "^#[0-9]+.*(DONE|pulse)|stat::|ERROR|SUMMARY" || true)
    if grep -q "ERROR: \|SUMMARY: " "build/fuzz/fuzz_$target.log"; then
        echo "fuzz_$target found a problem: build/fuzz/fuzz_$target.log, build/fuzz/crash-*"
        exit 1
    fi
done
