#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (-fsanitize=fuzzer,address,undefined;
# the libraries with coverage and the same sanitizers) and runs each one for
# its share of MINUTES: two thirds to fuzz_pack_load, one third to
# fuzz_roundtrip. Prints each target's executions and crashes; exits 1 if
# any crash, leak or timeout was found (the inputs are left in
# $build/fuzz/artifacts; minimise with the target's -minimize_crash=1 and
# add them to tests/fuzz/regressions/TARGET/).
#
# Usage: scripts/fuzz.sh [MINUTES]   (default 2; BUILD_DIR overrides build/)
# One in-process fuzzer per target, one after the other (no -jobs, which
# would fork and log into the working directory): CI machines here have 2
# shared cores.
set -euo pipefail
cd "$(dirname "$0")/.."

minutes=${1:-2}
if ! [[ "$minutes" =~ ^[0-9]+([.][0-9]+)?$ ]]; then
    echo "usage: scripts/fuzz.sh [MINUTES]" >&2
    exit 2
fi
cc=${FUZZ_CC:-clang}
if ! command -v "$cc" >/dev/null; then
    echo "scripts/fuzz.sh: $cc not found; libFuzzer needs clang" >&2
    exit 2
fi
build=${BUILD_DIR:-build}/fuzz
src=$(pwd)

san="-fsanitize=address,undefined -fno-sanitize-recover=all"
cmake -S . -B "$build" -DCMAKE_C_COMPILER="$cc" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DSKELCONV_WERROR=ON -DSKELCONV_BUILD_FUZZ=ON -DSKELCONV_BUILD_TESTS=OFF \
    -DSKELCONV_BUILD_PLAYER=OFF \
    -DCMAKE_C_FLAGS="-fsanitize=fuzzer-no-link $san -fno-omit-frame-pointer" \
    -DCMAKE_EXE_LINKER_FLAGS="$san" >/dev/null
cmake --build "$build" -j "$(nproc)" --target fuzz_pack_load fuzz_roundtrip

total_s=$(awk -v m="$minutes" 'BEGIN { s = int(m * 60); if (s < 3) s = 3; print s }')
status=0
summary=()
for target in pack_load roundtrip; do
    if [ "$target" = pack_load ]; then
        secs=$(( total_s * 2 / 3 ))
    else
        secs=$(( total_s - total_s * 2 / 3 ))
    fi
    [ "$secs" -ge 1 ] || secs=1
    work="$build/corpus-$target"     # grows; never written back into the repo
    art="$build/artifacts/$target"
    mkdir -p "$work" "$art"
    log="$build/fuzz_$target.log"
    echo "fuzz_$target: ${secs} s, corpus tests/fuzz/corpus/$target, log $log"
    set +e
    # ASan's leak check runs at exit; UBSan aborts on the first report.
    ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1} \
    UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
    "$build/tests/fuzz/fuzz_$target" \
        -max_total_time="$secs" -timeout=20 -rss_limit_mb=2048 \
        -max_len=65536 -dict="$src/tests/fuzz/pack.dict" -print_final_stats=1 \
        -artifact_prefix="$art/" "$work" "$src/tests/fuzz/corpus/$target" \
        "$src/tests/fuzz/regressions/$target" >"$log" 2>&1
    rc=$?
    set -e
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | awk '{s += $2} END {print s + 0}')
    crashes=$(find "$art" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' \
        -o -name 'oom-*' \) | wc -l)
    line="fuzz_$target: $execs executions in ${secs} s, $crashes crashes (exit $rc)"
    echo "$line"
    summary+=("$line")
    if [ "$rc" -ne 0 ] || [ "$crashes" -ne 0 ]; then
        status=1
        tail -n 40 "$log"
    fi
done
echo "---"
printf '%s\n' "${summary[@]}"
exit $status
