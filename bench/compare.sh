#!/usr/bin/env bash
# Compare two builds of the step benchmark on a noisy machine: runs them alternately, ROUNDS
# times each, and prints each one's median time per 1000 steps at 1 and 2 threads and the
# median of the per-round ratios (B / A; below 1 means B is faster). Alternating means both
# see the same spells of load from other jobs, which a pair of back-to-back runs does not.
#
#   bench/compare.sh BENCH_A BENCH_B [ROUNDS] [-- bench options]
#
# To measure a change against the commit before it:
#   git worktree add /tmp/fragkit-base HEAD~1
#   cmake -S /tmp/fragkit-base -B /tmp/fragkit-base/build -DFRAGKIT_WITH_RENDER=OFF -DFRAGKIT_BUILD_TESTS=OFF
#   cmake --build /tmp/fragkit-base/build --target fragkit_bench_step
#   bench/compare.sh /tmp/fragkit-base/build/bench/fragkit_bench_step build/release/bench/fragkit_bench_step 5 \
#       -- --packing ../shared/data/packings/packing_D60_H60_seed1.txt
set -euo pipefail
a=$1
b=$2
rounds=${3:-5}
shift $(($# >= 3 ? 3 : 2))
[[ ${1:-} == -- ]] && shift
opts=("--repeats" "3" "--steps" "1000" "$@")
log=$(mktemp)
trap 'rm -f "$log"' EXIT
for ((r = 0; r < rounds; r++)); do
    for which in A B; do
        bin=$a
        [[ $which == B ]] && bin=$b
        "$bin" "${opts[@]}" | sed -n "s/^threads=\([12]\)  median \([0-9.]*\) s.*/$r $which \1 \2/p" >>"$log"
    done
done
python3 - "$log" <<'EOF'
import statistics, sys
rows = [line.split() for line in open(sys.argv[1])]
t = {}
for r, which, threads, sec in rows:
    t[(int(r), which, int(threads))] = float(sec)
rounds = sorted({k[0] for k in t})
for threads in (1, 2):
    a = [t[(r, "A", threads)] for r in rounds if (r, "A", threads) in t]
    b = [t[(r, "B", threads)] for r in rounds if (r, "B", threads) in t]
    ratios = [t[(r, "B", threads)] / t[(r, "A", threads)] for r in rounds
              if (r, "A", threads) in t and (r, "B", threads) in t]
    print(f"{threads} thread(s): A median {statistics.median(a):.3f} s, B median "
          f"{statistics.median(b):.3f} s per 1000 steps; B/A median {statistics.median(ratios):.3f} "
          f"(range {min(ratios):.3f}-{max(ratios):.3f}, {len(ratios)} rounds)")
EOF
