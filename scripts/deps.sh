#!/usr/bin/env bash
# Installs the Debian packages skelconv needs, if any is missing.
# Sourced by demo.sh and test.sh; safe to run on its own.
set -euo pipefail

skelconv_packages=(
    build-essential cmake pkg-config
    ninja-build              # tests/test_install.sh builds examples/embed with Ninja
    libzstd-dev              # runtime and converter
    libmeshoptimizer-dev     # runtime (2.0 mesh decoders) and converter (mesh encoder)
    libassimp-dev libcjson-dev libstb-dev   # converter; the player's images and HUD font
    libglfw3-dev libgl-dev libgl1-mesa-dri  # player (Mesa)
    libgif-dev               # player: --gif
    xvfb xauth               # headless rendering and its tests
    clang-format             # the format target and format_check
    clang libclang-rt-dev    # the short libFuzzer pass in scripts/test.sh
    clang-tools              # scan-build: the static analyzer step in scripts/test.sh
    valgrind                 # memory checks of skelconv and the player (ctest -L valgrind)
)

missing=()
for p in "${skelconv_packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
    echo "skelconv: installing: ${missing[*]}"
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
