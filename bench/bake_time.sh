#!/usr/bin/env bash
# Bake time against assimp's own import, measured in one run.
#
# For each input, times (wall clock and CPU, the median of RUNS runs):
#   import    bench_import: aiImportFile of the same files with the
#             post-processing steps skelconv asks for, then release
#   import-0  the same with no post-processing (the fastest assimp can read)
#   bake      the whole skelconv command, pack written
# and prints the ratios bake/import, the figure issue 8 bounds (at most 2x,
# goal 1.5x). All three are whole processes timed the same way, so process
# start and library loading count on both sides.
#
# Usage: bench/bake_time.sh BUILD_DIR [SEED_DIR] [RUNS]
#   BUILD_DIR holds skelconv and bench/bench_import (build/full after
#   ./scripts/test.sh); SEED_DIR is ../shared/seed-assets (inputs it lacks
#   are skipped); RUNS defaults to 5. --json as a fourth argument prints one
#   JSON object per input instead of the table.
set -euo pipefail
build=$1
seeds=${2:-$(dirname "$0")/../../shared/seed-assets}
runs=${3:-5}
json=${4:-}
root=$(cd "$(dirname "$0")/.." && pwd)
skelconv=$build/skelconv
import=$build/bench/bench_import
for tool in "$skelconv" "$import"; do
    [ -x "$tool" ] || { echo "bake_time: $tool not found (build the full tree first)" >&2; exit 2; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# name|files assimp reads|the rest of skelconv's arguments
inputs=(
    "ArmyPilot.x|$seeds/armypilot/ArmyPilot.x|"
    "mannequin.fbx + run.fbx|$seeds/mannequin/mannequin.fbx $seeds/mannequin/run.fbx|--anim"
    "dwarf.x + avatar_walk.bvh|$seeds/dwarf/dwarf.x $seeds/dwarf/avatar_walk.bvh|--anim --map $root/assets/maps/dwarf.json"
    "sample.x + sample_walk.bvh|$root/assets/sample/sample.x $root/assets/sample/sample_walk.bvh|--anim --map $root/assets/maps/sample.json"
)

# Runs "$@" once and prints "wall cpu" in seconds.
time_once() {
    local TIMEFORMAT='%R %U %S'
    local t
    t=$( { time "$@" >/dev/null 2>"$tmp/err"; } 2>&1 ) || {
        echo "bake_time: failed: $*" >&2
        cat "$tmp/err" >&2
        exit 1
    }
    awk '{ printf "%.4f %.4f\n", $1, $2 + $3 }' <<<"$t"
}

# Median of RUNS timings of "$@": prints "wall cpu".
time_median() {
    local i
    for ((i = 0; i < runs; i++)); do time_once "$@"; done |
        sort -n -k1,1 | awk -v n="$runs" '{ w[NR] = $1; c[NR] = $2 }
            END { m = int((n + 1) / 2); printf "%s %s\n", w[m], c[m] }'
}

if [ -z "$json" ]; then
    printf '%-28s %9s %9s %9s %9s %9s %9s %7s %7s\n' input import import-0 bake \
        import-cpu imp0-cpu bake-cpu ratio ratio-0
fi
for entry in "${inputs[@]}"; do
    name=${entry%%|*}
    rest=${entry#*|}
    files=${rest%%|*}
    extra=${rest#*|}
    read -r -a f <<<"$files"
    [ -f "${f[0]}" ] || { echo "skip: ${f[0]} not found" >&2; continue; }
    # skelconv MODEL [--anim MOTION] [more args]
    args=("${f[0]}")
    if [ -n "$extra" ]; then
        read -r -a e <<<"$extra"
        args+=("${e[0]}" "${f[1]}" "${e[@]:1}")
    fi
    # One untimed run of each warms the page cache.
    time_once "$import" "${f[@]}" >/dev/null
    time_once "$skelconv" "${args[@]}" -q -o "$tmp/p.pack" >/dev/null
    read -r iw ic < <(time_median "$import" "${f[@]}")
    read -r i0w i0c < <(time_median "$import" --post none "${f[@]}")
    read -r bw bc < <(time_median "$skelconv" "${args[@]}" -q -o "$tmp/p.pack")
    ratio=$(awk -v b="$bw" -v i="$iw" 'BEGIN { printf "%.2f", b / i }')
    ratio0=$(awk -v b="$bw" -v i="$i0w" 'BEGIN { printf "%.2f", b / i }')
    if [ -n "$json" ]; then
        printf '{"input": "%s", "import_s": %s, "import_none_s": %s, "bake_s": %s, ' \
            "$name" "$iw" "$i0w" "$bw"
        printf '"import_cpu_s": %s, "import_none_cpu_s": %s, "bake_cpu_s": %s, ' "$ic" "$i0c" "$bc"
        printf '"ratio": %s, "ratio_none": %s}\n' "$ratio" "$ratio0"
    else
        printf '%-28s %9s %9s %9s %9s %9s %9s %6sx %6sx\n' "$name" "$iw" "$i0w" "$bw" \
            "$ic" "$i0c" "$bc" "$ratio" "$ratio0"
    fi
done
