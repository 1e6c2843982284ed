#!/usr/bin/env bash
# Installs what is missing, builds, bakes the bundled sample character and
# shows it: in a window when there is a display, else as pictures.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/deps.sh

build=${BUILD_DIR:-build}/full
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j "$(nproc)"

out="$build/demo"
mkdir -p "$out"
"$build/skelconv" assets/sample/sample.x -o "$out/sample.pack"
"$build/skelconv" --dump "$out/sample.pack"

if [ ! -x "$build/player" ]; then
    echo "demo: the player is not built; the dump above is what the pack holds."
    exit 0
fi
if [ -n "${DISPLAY:-}" ] && [ -z "${CI:-}" ]; then
    exec "$build/player" "$out/sample.pack"
fi
xvfb-run -a -s "-screen 0 1280x1024x24" \
    "$build/player" "$out/sample.pack" --contact-sheet "$out/sample-sheet.png" --frames 12
echo "demo: no display, so the sample was rendered to $out/sample-sheet.png"
