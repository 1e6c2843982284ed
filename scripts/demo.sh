#!/usr/bin/env bash
# Installs what is missing, builds, bakes the bundled sample character with
# its walk retargeted from a BVH of another skeleton (assets/maps/sample.json)
# and shows it: in a window when there is a display, else as pictures.
# (baked/sample.pack is made by the same skelconv command.)
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/deps.sh

build=${BUILD_DIR:-build}/full
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j "$(nproc)"

out="$build/demo"
mkdir -p "$out"
"$build/skelconv" assets/sample/sample.x \
    --anim assets/sample/sample_walk.bvh --map assets/maps/sample.json \
    -o "$out/sample.pack"
"$build/skelconv" --dump "$out/sample.pack"

if [ ! -x "$build/player" ]; then
    echo "demo: the player is not built; the dump above is what the pack holds."
    exit 0
fi
if [ -n "${DISPLAY:-}" ] && [ -z "${CI:-}" ]; then
    exec "$build/player" "$out/sample.pack" --clip walk
fi
xvfb-run -a -s "-screen 0 1280x1024x24" \
    "$build/player" "$out/sample.pack" --clip walk --contact-sheet "$out/sample-sheet.png" --frames 12
echo "demo: no display, so the sample's walk was rendered to $out/sample-sheet.png"
