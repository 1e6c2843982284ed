#!/usr/bin/env bash
# test_install.sh BUILD_DIR SOURCE_DIR [C_FLAGS] [LINKER_FLAGS]
#
# Installs BUILD_DIR to a temporary prefix and uses it from outside, as a
# project that embeds skelconv would:
#   - the files: bin/skelconv (and bin/player when built), the runtime
#     library, its headers under include/skelconv/, the CMake package, the
#     pkg-config file;
#   - pkg-config: a program compiled with `pkg-config --cflags --libs
#     skelconv-runtime` loads baked/sample.pack;
#   - examples/embed with Ninja: find_package(skelconv), the sample baked by
#     skelconv_add_pack, the program run; a second build does nothing;
#     touching the map (a copy) re-bakes the pack, and only that, and the
#     build after does nothing again.
# C_FLAGS and LINKER_FLAGS are the build's own (a sanitizer build's
# library needs its sanitizer in the program too). Exit 77 (skip) without
# ninja or pkg-config.
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
c_flags=${3:-}
link_flags=${4:-}
fail() { echo "FAIL: $*"; exit 1; }
ok() { echo "ok:   $*"; }
command -v ninja >/dev/null || { echo "SKIP: ninja not found (scripts/deps.sh installs ninja-build)"; exit 77; }
command -v pkg-config >/dev/null || { echo "SKIP: pkg-config not found"; exit 77; }

work=$(mktemp -d /tmp/skc-test-install-XXXXXX)
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"

cmake --install "$build" --prefix "$prefix" >"$work/install.log" || { cat "$work/install.log"; fail "cmake --install"; }
for f in bin/skelconv lib/libskelconv-runtime.a include/skelconv/skr.h include/skelconv/skr_pose.h \
         include/skelconv/skr_math.h include/skelconv/skelpack.h \
         lib/cmake/skelconv/skelconvConfig.cmake lib/cmake/skelconv/skelconvConfigVersion.cmake \
         lib/cmake/skelconv/skelconvTargets.cmake lib/cmake/skelconv/skelconv_add_pack.cmake \
         lib/pkgconfig/skelconv-runtime.pc; do
    [ -e "$prefix/$f" ] || fail "$f was not installed"
done
ok "installed: bin/skelconv, the runtime, its headers, the CMake package, the .pc file"
if [ -x "$build/runtime/player/player" ] || [ -x "$build/player" ]; then
    [ -x "$prefix/bin/player" ] || fail "bin/player was not installed"
    ok "installed: bin/player"
fi
"$prefix/bin/skelconv" --version | grep -q "pack format" || fail "the installed skelconv does not run"

# pkg-config, from the installed .pc alone (its prefix is where it lies).
cat >"$work/load.c" <<'C'
#include <stdio.h>
#include <skr.h>
int main(int argc, char **argv)
{
    skr_pack *pack = NULL;
    skr_result r = skr_pack_load_file(argv[argc - 1], NULL, &pack);
    if (r != SKR_OK) {
        printf("%s\n", skr_result_str(r));
        return 1;
    }
    printf("%u joints, %u clips\n", pack->joint_count, pack->clip_count);
    skr_pack_free(pack);
    return 0;
}
C
flags=$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs skelconv-runtime)
inc=$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags-only-I skelconv-runtime | sed 's/^ *-I//; s/ *$//')
[ "$(cd "$inc" 2>/dev/null && pwd -P)" = "$(cd "$prefix/include/skelconv" && pwd -P)" ] ||
    fail "pkg-config --cflags does not point into the prefix: $flags"
# shellcheck disable=SC2086
cc $c_flags "$work/load.c" -o "$work/load" $flags $link_flags || fail "cc with pkg-config's flags: $flags"
out=$("$work/load" "$src/baked/sample.pack") || fail "the pkg-config program: $out"
[ "$out" = "21 joints, 2 clips" ] || fail "the pkg-config program said: $out"
ok "pkg-config --cflags --libs skelconv-runtime: a program that loads baked/sample.pack ($out)"

# examples/embed, on copies of the sample and its map.
mkdir -p "$work/assets/sample" "$work/assets/maps"
cp "$src/assets/sample/sample.x" "$src/assets/sample/sample_skin.png" \
   "$src/assets/sample/sample_walk.bvh" "$work/assets/sample/"
cp "$src/assets/maps/sample.json" "$work/assets/maps/"
cmake -S "$src/examples/embed" -B "$work/embed" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
    -DSKELCONV_ASSETS_DIR="$work/assets" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_FLAGS="$c_flags" -DCMAKE_EXE_LINKER_FLAGS="$link_flags" \
    >"$work/configure.log" 2>&1 || { cat "$work/configure.log"; fail "configuring examples/embed"; }
ok "examples/embed configures against the installed package"
build_embed() { cmake --build "$work/embed" 2>&1 | tee "$work/build.log"; }
build_embed >/dev/null || { cat "$work/build.log"; fail "building examples/embed"; }
grep -q "Baking sample.pack" "$work/build.log" || fail "the first build did not bake the pack"
[ -f "$work/embed/sample.pack.d" ] || fail "no depfile next to the pack"
grep -q "assets/maps/sample.json" "$work/embed/sample.pack.d" || fail "the depfile does not name the map"
run=$("$work/embed/embed" "$work/embed/sample.pack") || { echo "$run"; fail "embed did not run"; }
echo "$run" | sed 's/^/      /'
echo "$run" | grep -q "21 joints, 1 mesh, 2 clips" || fail "embed did not load the pack"
echo "$run" | grep -q "skinned mesh 'body' on the CPU: 816 vertices" || fail "embed did not skin"
ok "built with Ninja: the pack baked by skelconv_add_pack, the program ran"

build_embed >/dev/null
grep -q "no work to do" "$work/build.log" || { cat "$work/build.log"; fail "a second build did something"; }
ok "a second build does nothing"

before=$(stat -c %Y.%N "$work/embed/sample.pack" 2>/dev/null || stat -c %Y "$work/embed/sample.pack")
sleep 1 # file systems with whole-second times
touch "$work/assets/maps/sample.json"
build_embed >/dev/null
grep -q "Baking sample.pack" "$work/build.log" || { cat "$work/build.log"; fail "touching the map did not re-bake"; }
grep -q "Linking" "$work/build.log" && fail "touching the map re-linked the program"
after=$(stat -c %Y.%N "$work/embed/sample.pack" 2>/dev/null || stat -c %Y "$work/embed/sample.pack")
[ "$before" != "$after" ] || fail "the pack was not written again"
ok "touching the map re-bakes the pack, and nothing else"
build_embed >/dev/null
grep -q "no work to do" "$work/build.log" || { cat "$work/build.log"; fail "the build after the re-bake did something"; }
ok "and the build after that does nothing"
echo "test_install: passed"
