#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test; ends with ctest's
# summary line. Usage: ./scripts/test.sh   (BUILD_DIR overrides build/)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
./scripts/deps.sh

build=${BUILD_DIR:-build}
jobs=$(nproc)

# The runtime alone, without assimp, cJSON, GLFW or GL (it needs libzstd
# and libmeshoptimizer, whose decoders read 2.0 mesh streams): it must build
# and pass its tests, runtime_deps among them, which checks that a program
# linked with the runtime needs nothing but libc, libm, libzstd and
# libmeshoptimizer.
cmake -S . -B "$build/runtime-only" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSKELCONV_WERROR=ON \
    -DSKELCONV_BUILD_CONVERTER=OFF -DSKELCONV_BUILD_PLAYER=OFF >/dev/null
cmake --build "$build/runtime-only" -j "$jobs"
(cd "$build/runtime-only" && ctest --output-on-failure -j "$jobs")

# The clang static analyzer over the runtime, converter, player and tools
# (not the tests), when scan-build is installed: any report fails the run.
# A Debug build, so the assertions that state invariants the analyzer cannot
# follow across calls are compiled in; --clean-first, as only the files that
# get compiled are analysed.
if command -v scan-build >/dev/null; then
    scan=(scan-build --status-bugs -o "$build/analyze/reports")
    "${scan[@]}" cmake -S . -B "$build/analyze" -DCMAKE_BUILD_TYPE=Debug \
        -DSKELCONV_BUILD_TESTS=OFF >/dev/null
    "${scan[@]}" cmake --build "$build/analyze" --clean-first -j "$jobs"
fi

# Everything with AddressSanitizer and UBSan: any report fails the run
# (exit code 86, which no test or tool uses, so a report in a spawned
# skelconv is not mistaken for its ordinary exit 1; UBSan does not recover).
# Valgrind cannot run sanitized binaries, so those tests run in the full
# build below. Mesa's software renderer leaks at exit inside its own
# unloaded driver, where LeakSanitizer cannot tell its frames from ours, so
# the player tests run here without leak detection; the player's own leaks
# are checked by valgrind_player_screenshot (tests/valgrind.supp names only
# Mesa, LLVM and GL dispatch objects).
san="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
cmake -S . -B "$build/asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSKELCONV_WERROR=ON \
    -DCMAKE_C_FLAGS="$san" -DCMAKE_CXX_FLAGS="$san" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build "$build/asan" -j "$jobs"
(
    cd "$build/asan"
    export ASAN_OPTIONS=exitcode=86:detect_leaks=1:abort_on_error=0
    export UBSAN_OPTIONS=exitcode=86:print_stacktrace=1:halt_on_error=1
    # assimp's own leaks on malformed files (tests/lsan.supp says which).
    export LSAN_OPTIONS=suppressions=$root/tests/lsan.supp:print_suppressions=0
    ctest --output-on-failure -j "$jobs" -LE valgrind -E '^test_player'
    ASAN_OPTIONS=exitcode=86:detect_leaks=0 ctest --output-on-failure -j "$jobs" -R '^test_player'
)

# A short libFuzzer pass over the pack reader and the writer round trip
# (docs/fuzzing.md), when clang is installed; SKELCONV_FUZZ_MINUTES=0 skips.
fuzz_minutes=${SKELCONV_FUZZ_MINUTES:-1}
if [ "$fuzz_minutes" != 0 ] && command -v clang >/dev/null; then
    BUILD_DIR="$build" ./scripts/fuzz.sh "$fuzz_minutes"
fi

# Everything, plus the valgrind runs (label "valgrind") of skelconv and the
# player.
cmake -S . -B "$build/full" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSKELCONV_WERROR=ON >/dev/null
cmake --build "$build/full" -j "$jobs"
cd "$build/full"
ctest --output-on-failure -j "$jobs"
