cmake_minimum_required(VERSION 3.16)
project(skelconv VERSION 0.1.0 LANGUAGES C CXX)

option(SKELCONV_BUILD_CONVERTER "Build skelconv (needs assimp, cJSON, zstd)" ON)
option(SKELCONV_BUILD_PLAYER "Build the player (needs GLFW, OpenGL, stb)" ON)
option(SKELCONV_BUILD_TESTS "Build the tests" ON)
option(SKELCONV_WERROR "Treat warnings as errors" OFF)
option(SKELCONV_BUILD_FUZZ "Build the libFuzzer targets (clang; see docs/fuzzing.md)" OFF)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
# The runtime decodes 2.0 mesh streams with meshoptimizer's decoders and the
# converter encodes them with it (Debian's libmeshoptimizer-dev ships a CMake
# package, no pkg-config file).
find_package(meshoptimizer REQUIRED CONFIG)

# Warnings are per target, never global.
function(skelconv_warnings target)
  if(MSVC)
    target_compile_options(${target} PRIVATE /W4 $<$<BOOL:${SKELCONV_WERROR}>:/WX>)
  else()
    target_compile_options(${target} PRIVATE
      -Wall -Wextra -Wshadow -Wcast-qual -Wno-missing-field-initializers
      $<$<COMPILE_LANGUAGE:C>:-Wstrict-prototypes>
      $<$<BOOL:${SKELCONV_WERROR}>:-Werror>)
  endif()
endfunction()

# ---- runtime: libc, libm, zstd and meshoptimizer only ---------------------
add_library(skr STATIC
  runtime/src/skr_result.c
  runtime/src/skr_crc32.c
  runtime/src/skr_math.c
  runtime/src/skr_pack.c
  runtime/src/skr_payload.c
  runtime/src/skr_pack_mesh.c
  runtime/src/skr_mesh_decode.c
  runtime/src/skr_pack_clip.c
  runtime/src/skr_clip_decode.c
  runtime/src/skr_zstd.c
  runtime/src/skr_sample.c
  runtime/src/skr_model.c
  runtime/src/skr_blend.c
  runtime/src/skr_skin.c
  runtime/src/skr_skin_dq.c
  runtime/src/skr_root_motion.c)
target_include_directories(skr PUBLIC runtime/include formats)
target_link_libraries(skr PUBLIC PkgConfig::ZSTD meshoptimizer::meshoptimizer m)
skelconv_warnings(skr)

# ---- converter -------------------------------------------------------------
if(SKELCONV_BUILD_CONVERTER)
  pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
  pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
  pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

  # Everything but the importer: no assimp here, so tests can drive it.
  add_library(skc_core STATIC
    tools/skelconv/skc_model.c
    tools/skelconv/skc_log.c
    tools/skelconv/skc_utf8.c
    tools/skelconv/skc_memory.c
    tools/skelconv/skc_outfile.c
    tools/skelconv/skc_up.c
    tools/skelconv/skc_process.c
    tools/skelconv/skc_resample.c
    tools/skelconv/skc_buf.c
    tools/skelconv/skc_file.c
    tools/skelconv/skc_texture_file.c
    tools/skelconv/skc_files.c
    tools/skelconv/skc_depfile.c
    tools/skelconv/skc_validate.c
    tools/skelconv/skc_anim_error.c
    tools/skelconv/skc_anim_encode.c
    tools/skelconv/skc_mesh_quant.c
    tools/skelconv/skc_mesh_error.c
    tools/skelconv/skc_mesh_encode.c
    tools/skelconv/skc_sections.c
    tools/skelconv/skc_write.c
    tools/skelconv/skc_dump.c
    tools/skelconv/skc_json_scan.c
    tools/skelconv/skc_map.c
    tools/skelconv/skc_pose.c
    tools/skelconv/skc_travel.c
    tools/skelconv/skc_retarget.c
    tools/skelconv/skc_retarget_name.c
    tools/skelconv/skc_retarget_own.c
    tools/skelconv/skc_retarget_result.c
    tools/skelconv/skc_names.c
    tools/skelconv/skc_body.c
    tools/skelconv/skc_automap.c
    tools/skelconv/skc_automap_write.c)
  target_include_directories(skc_core PUBLIC tools/skelconv)
  find_package(Threads REQUIRED)
  target_link_libraries(skc_core PUBLIC skr PkgConfig::ZSTD PkgConfig::CJSON PkgConfig::STB m
    Threads::Threads)
  skelconv_warnings(skc_core)

  # The importer (the only files that see assimp) and --verify, which reads
  # the source through assimp too.
  add_library(skc_import STATIC
    tools/skelconv/skc_import.c
    tools/skelconv/skc_import_survey.c
    tools/skelconv/skc_import_oom.c
    tools/skelconv/skc_import_guard.c
    tools/skelconv/skc_import_up.c
    tools/skelconv/skc_import_io.c
    tools/skelconv/skc_import_nodes.c
    tools/skelconv/skc_import_mesh.c
    tools/skelconv/skc_import_material.c
    tools/skelconv/skc_import_anim.c
    tools/skelconv/skc_source.c
    tools/skelconv/skc_verify.c
    tools/skelconv/skc_verify_mesh.c
    tools/skelconv/skc_bake.c)
  target_link_libraries(skc_import PUBLIC skc_core PRIVATE PkgConfig::ASSIMP)
  skelconv_warnings(skc_import)

  add_executable(skelconv tools/skelconv/skelconv_main.c)
  target_link_libraries(skelconv PRIVATE skc_import skc_core)
  skelconv_warnings(skelconv)

  add_executable(mksample tools/mksample/mksample.c tools/mksample/mksample_mocap.c)
  target_link_libraries(mksample PRIVATE skr PkgConfig::STB m)
  skelconv_warnings(mksample)

  # Mean grey-level difference of two pictures (tools/shotdiff/shotdiff.c).
  add_executable(shotdiff tools/shotdiff/shotdiff.c)
  target_link_libraries(shotdiff PRIVATE PkgConfig::STB m)
  skelconv_warnings(shotdiff)
endif()

# ---- player ----------------------------------------------------------------
if(SKELCONV_BUILD_PLAYER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/runtime/player/CMakeLists.txt)
  add_subdirectory(runtime/player)
endif()

# ---- formatting ------------------------------------------------------------
# `cmake --build B --target format` formats the tree; ctest's format_check
# fails when formatting would change a file.
find_program(SKELCONV_CLANG_FORMAT NAMES clang-format clang-format-14)
file(GLOB_RECURSE SKELCONV_FORMAT_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/formats/*.h
  ${CMAKE_CURRENT_SOURCE_DIR}/runtime/*.c ${CMAKE_CURRENT_SOURCE_DIR}/runtime/*.h
  ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.c ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.h
  ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.c ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.h
  ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.c)
if(SKELCONV_CLANG_FORMAT)
  add_custom_target(format
    COMMAND ${SKELCONV_CLANG_FORMAT} -i ${SKELCONV_FORMAT_SOURCES}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "clang-format the tree")
endif()

if(SKELCONV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# Fuzz replay drivers run with the tests; libFuzzer targets need _FUZZ.
if(SKELCONV_BUILD_TESTS OR SKELCONV_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

add_subdirectory(bench)
