#!/bin/bash
# Builds the libFuzzer targets in build-fuzz (clang; every library instrumented for coverage and
# built with ASan/UBSan) and runs each one for SECONDS (default 60) on a temporary copy of its
# seed corpus, so nothing new is ever written into the repository. Fails on the first crash,
# leak, timeout or sanitizer report; the input that did it is kept in $FUZZ_ARTIFACTS (default
# a temporary folder, printed).
#   bash fuzz/run_short.sh [SECONDS] [TARGET...]
set -euo pipefail
seconds=${1:-60}
shift || true
root=$(cd "$(dirname "$0")/.." && pwd)
build=${FUZZ_BUILD_DIR:-$root/build-fuzz}
jobs=${FUZZ_JOBS:-2}

CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DTFWARP_FUZZ=ON -DTFWARP_TESTS=OFF \
    -DTFWARP_SANITIZE=ON -DTFWARP_WERROR="${TFWARP_WERROR:-OFF}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_FLAGS=-fsanitize=fuzzer-no-link -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link >/dev/null
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    for src in "$root"/fuzz/fuzz_*.cpp; do targets+=("$(basename "$src" .cpp)"); done
fi
cmake --build "$build" -j"$jobs" --target "${targets[@]}"

work=$(mktemp -d)
artifacts=${FUZZ_ARTIFACTS:-$work/artifacts}
mkdir -p "$artifacts"
trap 'rm -rf "$work/corpus"' EXIT
status=0
for t in "${targets[@]}"; do
    mkdir -p "$work/corpus/$t"
    if [ -d "$root/fuzz/corpus/$t" ]; then cp -r "$root/fuzz/corpus/$t/." "$work/corpus/$t/"; fi
    echo "== $t: ${seconds}s"
    # -timeout: one input taking longer than this is a hang; -rss_limit_mb: a runaway allocation.
    if ! ASAN_OPTIONS=detect_leaks=1 "$build/fuzz/$t" "$work/corpus/$t" \
            -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
            -artifact_prefix="$artifacts/$t-" -print_final_stats=1 >"$work/$t.log" 2>&1; then
        tail -n 60 "$work/$t.log"
        echo "FAIL: $t crashed; input kept in $artifacts" >&2
        status=1
    else
        grep -E '^(#[0-9]+ *DONE|stat::number_of_executed_units|stat::peak_rss_mb)' "$work/$t.log" || true
        echo "ok: $t"
    fi
done
exit $status
