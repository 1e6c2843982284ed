#!/usr/bin/env bash
# The clip codec's size/error curve: each input baked at several --max-error
# values, the CLIP section's stored bytes and the largest error the pack
# records (model units and as a fraction of the tolerance), as CSV on
# standard output. docs/compression.md shows the result and
# bench/plot_codec_curve.py draws it.
#
# Usage: bench/codec_curve.sh SKELCONV SEED_DIR MOCAP.bvh > curve.csv
#   SEED_DIR is ../shared/seed-assets (inputs it lacks are skipped), and
#   MOCAP.bvh the 120 Hz capture clip from `mksample --mocap`.
set -euo pipefail
skelconv=$1 seeds=$2 mocap=$3
root=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
errors="2e-5 5.6e-5 1e-4 2e-4 5.6e-4 1e-3 2e-3 5e-3"

# name|inputs
inputs=(
    "ArmyPilot.x (20 clips, 30 Hz)|$seeds/armypilot/ArmyPilot.x --map $root/assets/maps/armypilot.json"
    "run.fbx (30 Hz)|$seeds/mannequin/run.fbx"
    "avatar_walk.bvh (15 Hz)|$seeds/dwarf/avatar_walk.bvh"
    "sample walk (60 Hz)|$root/assets/sample/sample_walk.bvh"
    "capture clip (24 s, 120 Hz)|$mocap"
)
echo "input,max_error,clip_bytes,reached_error_units,reached_fraction"
for entry in "${inputs[@]}"; do
    name=${entry%%|*}
    args=${entry#*|}
    first=${args%% *}
    [ -f "$first" ] || { echo "skip: $first not found" >&2; continue; }
    for e in $errors; do
        # shellcheck disable=SC2086
        "$skelconv" $args -o "$tmp/p.pack" -q --max-error "$e"
        "$skelconv" --dump "$tmp/p.pack" --json > "$tmp/p.json"
        python3 - "$tmp/p.json" "$name" "$e" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
clip = sum(s["stored_size"] for s in d["sections"] if s["tag"] == "CLIP")
meta = {m["key"]: m["value"] for m in d["meta"]}
tol = float(meta.get("compression.max_error", "nan"))
worst = max((c["max_error"] for c in d["clips"]), default=0.0)
print('"%s",%s,%d,%.6g,%.4f' % (sys.argv[2], sys.argv[3], clip, worst, worst / tol))
PY
    done
done
