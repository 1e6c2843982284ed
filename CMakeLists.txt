cmake_minimum_required(VERSION 3.16)
project(skelconv VERSION 0.1.0 LANGUAGES C CXX)

option(SKELCONV_BUILD_CONVERTER "Build skelconv (needs assimp, cJSON, zstd)" ON)
option(SKELCONV_BUILD_PLAYER "Build the player (needs GLFW, OpenGL, stb)" ON)
option(SKELCONV_BUILD_TESTS "Build the tests" ON)
option(SKELCONV_WERROR "Treat warnings as errors" OFF)
option(SKELCONV_BUILD_FUZZ "Build the libFuzzer targets (clang; see docs/fuzzing.md)" OFF)
option(SKELCONV_BUILD_BENCH "Build the runtime benchmark (the bench target)" ON)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CheckLibraryExists)

find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
# The runtime decodes 2.0 mesh streams with meshoptimizer's decoders and the
# converter encodes them with it (Debian's libmeshoptimizer-dev ships a CMake
# package, no pkg-config file).
find_package(meshoptimizer REQUIRED CONFIG)

# libm where the C library keeps its maths apart (not on macOS or MSVC).
check_library_exists(m cos "" SKELCONV_HAVE_LIBM)
if(SKELCONV_HAVE_LIBM)
  set(SKELCONV_LIBM m)
else()
  set(SKELCONV_LIBM "")
endif()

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

# The clip encoder measures its error with the very float operations the
# decoder runs (tools/skelconv/skc_anim_track.c, runtime/src/skr_clip_decode.c),
# so neither may fuse a * b + c into one rounding where the other does not:
# GCC contracts by default in GNU C mode whenever the target has FMA
# (-march=native on x86-64, aarch64). Explicit FMA intrinsics are unaffected.
function(skelconv_exact_float target)
  if(NOT MSVC)
    target_compile_options(${target} PRIVATE -ffp-contract=off)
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
  runtime/src/skr_track_table.c
  runtime/src/skr_clip_decode.c
  runtime/src/skr_zstd.c
  runtime/src/skr_sample.c
  runtime/src/skr_model.c
  runtime/src/skr_blend.c
  runtime/src/skr_skin.c
  runtime/src/skr_skin_dq.c
  runtime/src/skr_root_motion.c)
target_include_directories(skr PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/runtime/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/formats>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/skelconv>)
target_link_libraries(skr PUBLIC PkgConfig::ZSTD meshoptimizer::meshoptimizer ${SKELCONV_LIBM})
# Installed as libskelconv-runtime.a, exported as skelconv::runtime.
set_target_properties(skr PROPERTIES OUTPUT_NAME skelconv-runtime EXPORT_NAME runtime)
add_library(skelconv::runtime ALIAS skr)
skelconv_warnings(skr)
skelconv_exact_float(skr)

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
    tools/skelconv/skc_up.c
    tools/skelconv/skc_process.c
    tools/skelconv/skc_resample.c
    tools/skelconv/skc_buf.c
    tools/skelconv/skc_file.c
    tools/skelconv/skc_texture_file.c
    tools/skelconv/skc_file_list.c
    tools/skelconv/skc_depfile.c
    tools/skelconv/skc_validate.c
    tools/skelconv/skc_anim_error.c
    tools/skelconv/skc_anim_encode.c
    tools/skelconv/skc_anim_refine.c
    tools/skelconv/skc_anim_stream.c
    tools/skelconv/skc_anim_track.c
    tools/skelconv/skc_anim_shift.c
    tools/skelconv/skc_mesh_quant.c
    tools/skelconv/skc_mesh_error.c
    tools/skelconv/skc_mesh_encode.c
    tools/skelconv/skc_parallel.c
    tools/skelconv/skc_sections.c
    tools/skelconv/skc_track_table.c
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
  target_link_libraries(skc_core PUBLIC skr PkgConfig::ZSTD PkgConfig::CJSON PkgConfig::STB
                        ${SKELCONV_LIBM} Threads::Threads)
  skelconv_warnings(skc_core)
  skelconv_exact_float(skc_core)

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
    tools/skelconv/skc_texture_decode.c
    tools/skelconv/skc_import_anim.c
    tools/skelconv/skc_source.c
    tools/skelconv/skc_verify.c
    tools/skelconv/skc_verify_mesh.c
    tools/skelconv/skc_verify_codec.c
    tools/skelconv/skc_bake.c)
  target_link_libraries(skc_import PUBLIC skc_core PRIVATE PkgConfig::ASSIMP)
  skelconv_warnings(skc_import)

  add_executable(skelconv tools/skelconv/skelconv_main.c)
  target_link_libraries(skelconv PRIVATE skc_import skc_core)
  skelconv_warnings(skelconv)
  add_executable(skelconv::skelconv ALIAS skelconv)

  add_executable(mksample tools/mksample/mksample.c tools/mksample/mksample_mocap.c)
  target_link_libraries(mksample PRIVATE skr PkgConfig::STB ${SKELCONV_LIBM})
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
  ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.c
  ${CMAKE_CURRENT_SOURCE_DIR}/examples/*.c)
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

if(SKELCONV_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# ---- packs as build targets, from this tree too --------------------------------
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/skelconv_add_pack.cmake)

# ---- install: the programs, the runtime, its headers, CMake and pkg-config ----
# `cmake --install BUILD --prefix P` gives P/bin/skelconv, P/bin/player,
# P/lib/libskelconv-runtime.a, P/include/skelconv/*.h,
# P/lib/cmake/skelconv/ (find_package(skelconv CONFIG): skelconv::runtime,
# skelconv::skelconv, skelconv_add_pack) and P/lib/pkgconfig/skelconv-runtime.pc.
include(CMakePackageConfigHelpers)
set(SKELCONV_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/skelconv)
install(TARGETS skr EXPORT skelconvTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(TARGET skelconv)
  install(TARGETS skelconv EXPORT skelconvTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
if(TARGET player)
  install(TARGETS player RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(FILES runtime/include/skr.h runtime/include/skr_math.h runtime/include/skr_pose.h
              formats/skelpack.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/skelconv)
install(EXPORT skelconvTargets NAMESPACE skelconv:: DESTINATION ${SKELCONV_CMAKE_DIR})
configure_package_config_file(cmake/skelconvConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/skelconvConfig.cmake INSTALL_DESTINATION ${SKELCONV_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/skelconvConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/skelconvConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/skelconvConfigVersion.cmake
              cmake/skelconv_add_pack.cmake
        DESTINATION ${SKELCONV_CMAKE_DIR})
# The .pc finds its prefix from where it lies, so the install is relocatable.
file(RELATIVE_PATH SKELCONV_PC_UP /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" SKELCONV_PC_UP "${SKELCONV_PC_UP}")
set(SKELCONV_PC_LIBM "")
if(SKELCONV_HAVE_LIBM)
  set(SKELCONV_PC_LIBM -lm)
endif()
# meshoptimizer has no .pc file (Debian ships its CMake package): it is
# linked by name, from the system's library path.
set(SKELCONV_PC_MESHOPT -lmeshoptimizer)
configure_file(cmake/skelconv-runtime.pc.in ${CMAKE_CURRENT_BINARY_DIR}/skelconv-runtime.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/skelconv-runtime.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
