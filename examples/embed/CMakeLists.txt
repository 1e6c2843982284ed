# examples/embed - a program that uses an installed skelconv the way an
# engine would: find_package(skelconv), bake a pack as part of the build
# (skelconv_add_pack), link the runtime (skelconv::runtime).
#
#   cmake -S examples/embed -B build-embed -G Ninja -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-embed
#   build-embed/embed build-embed/sample.pack
#
# SKELCONV_ASSETS_DIR is the folder holding sample/ and maps/ (default:
# the assets/ of the skelconv tree this example sits in).
cmake_minimum_required(VERSION 3.20)
project(skelconv_embed VERSION 1.0 LANGUAGES C)

find_package(skelconv 0.1 CONFIG REQUIRED)

set(SKELCONV_ASSETS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../assets" CACHE PATH
    "The folder with sample/ (the sample character) and maps/")
set(assets "${SKELCONV_ASSETS_DIR}")

# The sample character, its walk retargeted through its map: re-baked when
# the model, its texture, the walk or the map changes.
skelconv_add_pack(sample_pack
  OUTPUT sample.pack
  INPUT "${assets}/sample/sample.x"
  ARGS --anim "${assets}/sample/sample_walk.bvh" --map "${assets}/maps/sample.json")

add_executable(embed embed.c)
set_target_properties(embed PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_link_libraries(embed PRIVATE skelconv::runtime)
add_dependencies(embed sample_pack)
