#!/usr/bin/env bash
# Bake the sample and the seed characters with their motion files and maps
# (assets/maps/) and render a contact sheet of each travelling clip, to look
# at: feet planted, arms natural, nobody sinking into the floor.
#
#   scripts/seed-sheets.sh BUILD_DIR [OUT_DIR]
#
# BUILD_DIR holds skelconv and runtime/player/player (any cmake build of this
# tree). OUT_DIR (default BUILD_DIR/seed-sheets) receives the packs and PNGs;
# packs baked from seed assets must never be committed. Seeds are read from
# $SKELCONV_SEED_DIR (default ../shared/seed-assets); missing ones are skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:?usage: scripts/seed-sheets.sh BUILD_DIR [OUT_DIR]}
out=${2:-$build/seed-sheets}
seed=${SKELCONV_SEED_DIR:-../shared/seed-assets}
skelconv="$build/skelconv"
player="$build/runtime/player/player"
[ -x "$player" ] || player="$build/player"
mkdir -p "$out"

# sheet PACK CLIP NAME: a side view and a three-quarter view.
sheet() {
    xvfb-run -a -s "-screen 0 1280x1024x24" "$player" "$1" --clip "$2" \
        --contact-sheet "$out/$3-side.png" --frames 9 --camera 90,5,0.8 --size 300x300
    xvfb-run -a -s "-screen 0 1280x1024x24" "$player" "$1" --clip "$2" \
        --contact-sheet "$out/$3-front.png" --frames 9 --camera 30,10,0.8 --size 300x300
}

"$skelconv" -q assets/sample/sample.x --anim assets/sample/sample_walk.bvh \
    --map assets/maps/sample.json -o "$out/sample.pack"
sheet "$out/sample.pack" walk sample-walk

if [ -f "$seed/armypilot/ArmyPilot.x" ]; then
    "$skelconv" -q "$seed/armypilot/ArmyPilot.x" --map assets/maps/armypilot.json \
        -o "$out/pilot.pack"
    for clip in Run_Forwards Walk_Backwards Strafe_Left Idle; do
        sheet "$out/pilot.pack" "$clip" "pilot-$clip"
    done
else
    echo "seed-sheets: skipping ArmyPilot ($seed/armypilot/ArmyPilot.x not present)"
fi
if [ -f "$seed/mannequin/mannequin.fbx" ]; then
    "$skelconv" -q "$seed/mannequin/mannequin.fbx" --anim "$seed/mannequin/run.fbx" \
        -o "$out/mannequin.pack"
    sheet "$out/mannequin.pack" 0 mannequin-run
else
    echo "seed-sheets: skipping the mannequin ($seed/mannequin/mannequin.fbx not present)"
fi
if [ -f "$seed/dwarf/dwarf.x" ]; then
    for map in dwarf dwarf-full; do
        "$skelconv" -q "$seed/dwarf/dwarf.x" --anim "$seed/dwarf/avatar_walk.bvh" \
            --map "assets/maps/$map.json" -o "$out/$map.pack"
        sheet "$out/$map.pack" walk "$map-walk"
    done
    sheet "$out/dwarf.pack" AnimationSet0 dwarf-own
else
    echo "seed-sheets: skipping the dwarf ($seed/dwarf/dwarf.x not present)"
fi
echo "seed-sheets: contact sheets in $out"
