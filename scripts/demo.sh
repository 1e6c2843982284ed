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

player="$build/runtime/player/player"
if [ ! -x "$player" ]; then
    echo "demo: the player was not built; the dump above is what the pack holds." >&2
    exit 1
fi
if [ -n "${DISPLAY:-}" ] && [ -z "${CI:-}" ]; then
    exec "$player" "$out/sample.pack" --clip walk
fi
case "$out" in
    /*) sheet="$out/sample-walk.png" ;;
    *) sheet="$(pwd)/$out/sample-walk.png" ;;
esac
xvfb-run -a -s "-screen 0 1280x1024x24" \
    "$player" "$out/sample.pack" --clip walk --contact-sheet "$sheet" --frames 12
xvfb-run -a -s "-screen 0 1280x1024x24" \
    "$player" "$out/sample.pack" --clip wave --contact-sheet "${sheet%walk.png}wave.png" --frames 6
# One loop of the walk as an animated GIF, small enough for the README
# (docs/images/sample-walk.gif is this file).
xvfb-run -a -s "-screen 0 1280x1024x24" \
    "$player" "$out/sample.pack" --clip walk --gif "${sheet%.png}.gif" --size 200x150 --fps 10
echo "demo: no display, so the sample was rendered instead:"
echo "  $sheet (its walk, retargeted from sample_walk.bvh)"
echo "  ${sheet%walk.png}wave.png (its own clip)"
echo "  ${sheet%.png}.gif (one loop of the walk)"
