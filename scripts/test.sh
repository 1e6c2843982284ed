#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test; ends with ctest's
# summary line. Usage: ./scripts/test.sh   (BUILD_DIR overrides build/)
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/deps.sh

build=${BUILD_DIR:-build}
jobs=$(nproc)

# The runtime alone, without assimp, cJSON, GLFW or GL: it must build and
# pass its tests.
cmake -S . -B "$build/runtime-only" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSKELCONV_WERROR=ON \
    -DSKELCONV_BUILD_CONVERTER=OFF -DSKELCONV_BUILD_PLAYER=OFF >/dev/null
cmake --build "$build/runtime-only" -j "$jobs"
(cd "$build/runtime-only" && ctest --output-on-failure -j "$jobs")

# Everything.
cmake -S . -B "$build/full" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSKELCONV_WERROR=ON >/dev/null
cmake --build "$build/full" -j "$jobs"
cd "$build/full"
ctest --output-on-failure -j "$jobs"
