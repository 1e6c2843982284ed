# One test file and one ctest entry per module (../shared/STYLE.md section 10).
# Tests that need the converter are only added when it is built.

set(SKELCONV_SEED_DIR "${CMAKE_SOURCE_DIR}/../shared/seed-assets" CACHE PATH
    "The course's seed characters (never committed); tests SKIP when absent")

function(skelconv_test name)
  add_executable(${name} ${name}.c ${ARGN})
  target_link_libraries(${name} PRIVATE skr)
  skelconv_warnings(${name})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "SKELCONV_SOURCE_DIR=${CMAKE_SOURCE_DIR};SKELCONV_SEED_DIR=${SKELCONV_SEED_DIR}"
    SKIP_RETURN_CODE 77)
endfunction()

# ---- runtime tests (no assimp, cJSON, GLFW or GL needed) ----
# BEGIN runtime tests
skelconv_test(test_math)
skelconv_test(test_pack test_pack_builder.c)
skelconv_test(test_sample test_pack_builder.c)
skelconv_test(test_clip_decode test_pack_builder.c test_clip_damage.c)
skelconv_test(test_track_table test_pack_builder.c test_clip_damage.c)
# White-box: the reference decoder reads the clip's stream (skr_clip_internal.h).
skelconv_test(test_clip_decode_ref test_pack_builder.c)
target_include_directories(test_clip_decode_ref PRIVATE ${CMAKE_SOURCE_DIR}/runtime/src)
# The same against the runtime built with the decoder's plain-C path
# (runtime/src/skr_v4.h, SKR_V4_PORTABLE), which targets without SSE2 take.
get_target_property(SKELCONV_RUNTIME_SOURCES skr SOURCES)
list(TRANSFORM SKELCONV_RUNTIME_SOURCES PREPEND "${CMAKE_SOURCE_DIR}/")
add_library(skr_portable STATIC ${SKELCONV_RUNTIME_SOURCES})
target_compile_definitions(skr_portable PRIVATE SKR_V4_PORTABLE)
target_include_directories(skr_portable PUBLIC ${CMAKE_SOURCE_DIR}/runtime/include
                           ${CMAKE_SOURCE_DIR}/formats)
target_link_libraries(skr_portable PUBLIC PkgConfig::ZSTD meshoptimizer::meshoptimizer
                      ${SKELCONV_LIBM})
skelconv_warnings(skr_portable)
skelconv_exact_float(skr_portable)
add_executable(test_clip_decode_ref_portable test_clip_decode_ref.c test_pack_builder.c)
target_include_directories(test_clip_decode_ref_portable PRIVATE ${CMAKE_SOURCE_DIR}/runtime/src)
target_link_libraries(test_clip_decode_ref_portable PRIVATE skr_portable)
skelconv_warnings(test_clip_decode_ref_portable)
add_test(NAME test_clip_decode_ref_portable COMMAND test_clip_decode_ref_portable)
set_tests_properties(test_clip_decode_ref_portable PROPERTIES
  ENVIRONMENT "SKELCONV_SOURCE_DIR=${CMAKE_SOURCE_DIR}" SKIP_RETURN_CODE 77)
skelconv_test(test_mesh_decode)
# END runtime tests

# ---- the runtime's dependencies: libc, libm, libzstd, libmeshoptimizer ----
find_program(SKELCONV_READELF NAMES readelf)
if(SKELCONV_READELF AND NOT WIN32 AND NOT APPLE)
  add_test(NAME runtime_deps
    COMMAND ${CMAKE_COMMAND} -DREADELF=${SKELCONV_READELF} -DPROGRAM=$<TARGET_FILE:test_pack>
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_runtime_deps.cmake)
endif()

# ---- formatting: the tree is as clang-format leaves it ----
if(SKELCONV_CLANG_FORMAT)
  add_test(NAME format_check
    COMMAND ${SKELCONV_CLANG_FORMAT} --dry-run -Werror ${SKELCONV_FORMAT_SOURCES}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endif()

# ---- golden packs and C++ compatibility of the public headers ----
skelconv_test(test_baked)
add_executable(test_headers_cpp test_headers_cpp.cpp)
target_link_libraries(test_headers_cpp PRIVATE skr)
skelconv_warnings(test_headers_cpp)
add_test(NAME test_headers_cpp COMMAND test_headers_cpp)

# ---- runtime pose tests: blending, skinning, root motion ----
# BEGIN pose tests
skelconv_test(test_blend)
skelconv_test(test_skin)
skelconv_test(test_skin_dq)
skelconv_test(test_root_motion test_pack_builder.c)
# END pose tests

if(SKELCONV_BUILD_CONVERTER)
  # ---- converter tests ----
  # BEGIN converter tests
  skelconv_test(test_process)
  target_link_libraries(test_process PRIVATE skc_core)
  skelconv_test(test_resample)
  target_link_libraries(test_resample PRIVATE skc_core)
  skelconv_test(test_mesh_encode)
  target_link_libraries(test_mesh_encode PRIVATE skc_core)
  skelconv_test(test_utf8)
  target_link_libraries(test_utf8 PRIVATE skc_core)
  skelconv_test(test_file)
  target_link_libraries(test_file PRIVATE skc_core)
  # test_up also imports assets/sample and the seed characters when present.
  skelconv_test(test_up)
  target_link_libraries(test_up PRIVATE skc_import skc_core)
  # test_import also reads $SKELCONV_SEED_DIR and assets/sample when present.
  skelconv_test(test_import)
  target_link_libraries(test_import PRIVATE skc_import skc_core)
  skelconv_test(test_texture_decode)
  target_link_libraries(test_texture_decode PRIVATE skc_import skc_core)
  # test_import_robust: files it makes (scaled, renamed, skeleton-only, ...).
  skelconv_test(test_import_robust)
  target_link_libraries(test_import_robust PRIVATE skc_import skc_core)
  # END converter tests

  # BEGIN retarget tests
  skelconv_test(test_map)
  target_link_libraries(test_map PRIVATE skc_core)
  # test_retarget also runs assets/maps/sample.json through the importer.
  skelconv_test(test_retarget)
  target_link_libraries(test_retarget PRIVATE skc_import skc_core)
  # test_automap also suggests maps for the sample and, when present, the
  # seed characters, through the importer.
  skelconv_test(test_automap)
  target_link_libraries(test_automap PRIVATE skc_import skc_core)
  # END retarget tests

  # ---- CLI and seed-asset tests ----
  # BEGIN cli tests
  skelconv_test(test_write)
  target_link_libraries(test_write PRIVATE skc_core)
  skelconv_test(test_parallel)
  target_link_libraries(test_parallel PRIVATE skc_core)
  skelconv_test(test_anim_encode)
  target_link_libraries(test_anim_encode PRIVATE skc_core)

  skelconv_test(test_roundtrip)
  target_link_libraries(test_roundtrip PRIVATE skc_import skc_core)

  # These run the built binary; its path is the test's argument.
  foreach(cli_test test_cli test_seed)
    add_executable(${cli_test} ${cli_test}.c)
    target_link_libraries(${cli_test} PRIVATE skr PkgConfig::CJSON)
    target_include_directories(${cli_test} PRIVATE ${CMAKE_SOURCE_DIR}/tools/skelconv)
    skelconv_warnings(${cli_test})
    add_dependencies(${cli_test} skelconv)
    add_test(NAME ${cli_test} COMMAND ${cli_test} $<TARGET_FILE:skelconv>)
    set_tests_properties(${cli_test} PROPERTIES
      ENVIRONMENT "SKELCONV_SOURCE_DIR=${CMAKE_SOURCE_DIR};SKELCONV_SEED_DIR=${SKELCONV_SEED_DIR}"
      SKIP_RETURN_CODE 77)
  endforeach()
  # END cli tests

  # BEGIN verify tests
  # test_verify runs `skelconv --verify` (path as its argument) on the sample,
  # the retargeted sample walk and, when present, the seed characters; it
  # also calls the source evaluator and --tolerance parser directly.
  add_executable(test_verify test_verify.c)
  target_link_libraries(test_verify PRIVATE skc_import skc_core skr PkgConfig::CJSON)
  target_compile_definitions(test_verify PRIVATE _POSIX_C_SOURCE=200809L)
  skelconv_warnings(test_verify)
  add_dependencies(test_verify skelconv)
  add_test(NAME test_verify COMMAND test_verify $<TARGET_FILE:skelconv>)
  set_tests_properties(test_verify PROPERTIES
    ENVIRONMENT "SKELCONV_SOURCE_DIR=${CMAKE_SOURCE_DIR};SKELCONV_SEED_DIR=${SKELCONV_SEED_DIR}"
    SKIP_RETURN_CODE 77)
  # test_bake: skc_bake in this process and through the binary (its
  # argument): the files read, the depfile, the same bytes every way.
  add_executable(test_bake test_bake.c)
  target_link_libraries(test_bake PRIVATE skc_import skc_core skr)
  skelconv_warnings(test_bake)
  add_dependencies(test_bake skelconv)
  add_test(NAME test_bake COMMAND test_bake $<TARGET_FILE:skelconv>)
  set_tests_properties(test_bake PROPERTIES
    ENVIRONMENT "SKELCONV_SOURCE_DIR=${CMAKE_SOURCE_DIR}" SKIP_RETURN_CODE 77)
  # test_install: `cmake --install` to a temporary prefix, a program built
  # with pkg-config, and examples/embed built with Ninja against the
  # package (re-baked when its map is touched, a no-op second build).
  add_test(NAME test_install
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_SOURCE_DIR} "${CMAKE_C_FLAGS}" "${CMAKE_EXE_LINKER_FLAGS}")
  set_tests_properties(test_install PROPERTIES SKIP_RETURN_CODE 77 LABELS "install")
  # END verify tests
endif()

# BEGIN seed e2e tests
# The characters end to end: sample, and the seed characters when present,
# baked with their --anim files and assets/maps/*.json through the binary.
if(SKELCONV_BUILD_CONVERTER)
  add_executable(test_seed_e2e test_seed_e2e.c)
  target_link_libraries(test_seed_e2e PRIVATE skr PkgConfig::CJSON ${SKELCONV_LIBM})
  skelconv_warnings(test_seed_e2e)
  add_dependencies(test_seed_e2e skelconv)
  add_test(NAME test_seed_e2e COMMAND test_seed_e2e $<TARGET_FILE:skelconv>)
  set_tests_properties(test_seed_e2e PROPERTIES
    ENVIRONMENT "SKELCONV_SOURCE_DIR=${CMAKE_SOURCE_DIR};SKELCONV_SEED_DIR=${SKELCONV_SEED_DIR}"
    SKIP_RETURN_CODE 77)
endif()
# END seed e2e tests

if(SKELCONV_BUILD_PLAYER AND TARGET player)
  # ---- player tests (headless, under Xvfb) ----
  # BEGIN player tests
  # The player tests spawn the player (and skelconv, to bake the sample) and
  # compare its screenshots. They run under xvfb-run with Mesa's software
  # renderer; without xvfb-run they SKIP unless a display is already set.
  find_program(SKELCONV_XVFB_RUN xvfb-run)
  if(NOT TARGET PkgConfig::STB)
    pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
  endif()
  if(SKELCONV_XVFB_RUN)
    set(player_display ${SKELCONV_XVFB_RUN} -a -s "-screen 0 1280x1024x24")
  else()
    set(player_display "")
  endif()
  if(TARGET skelconv)
    set(player_skelconv $<TARGET_FILE:skelconv>)
  else()
    set(player_skelconv ${CMAKE_BINARY_DIR}/skelconv-not-built)
  endif()
  set(player_work ${CMAKE_BINARY_DIR}/player-tests)
  set(player_sample ${CMAKE_SOURCE_DIR}/assets/sample)
  foreach(player_test test_player test_player_seed test_player_cli test_player_mesh)
    add_executable(${player_test} ${player_test}.c)
    target_link_libraries(${player_test} PRIVATE skr PkgConfig::STB ${SKELCONV_LIBM})
    target_compile_definitions(${player_test} PRIVATE _POSIX_C_SOURCE=200809L)
    skelconv_warnings(${player_test})
    add_dependencies(${player_test} player)
    if(TARGET skelconv)
      add_dependencies(${player_test} skelconv)
    endif()
  endforeach()
  add_test(NAME test_player COMMAND ${player_display} $<TARGET_FILE:test_player>
           $<TARGET_FILE:player> ${player_skelconv} ${player_work}/sample
           ${player_sample}/sample.x ${player_sample}/sample_walk.bvh)
  add_test(NAME test_player_seed COMMAND ${player_display} $<TARGET_FILE:test_player_seed>
           $<TARGET_FILE:player> ${player_skelconv} ${player_work}/seed)
  add_test(NAME test_player_cli COMMAND $<TARGET_FILE:test_player_cli>
           $<TARGET_FILE:player> ${player_work}/cli ${player_skelconv} ${player_sample}/sample.x)
  # The HUD, labels, dual quaternions, GIFs and the up axis, on
  # baked/sample.pack and on packs the tests build (test_pack_builder).
  foreach(player_test test_player_dq test_player_hud test_player_up test_player_gif)
    add_executable(${player_test} ${player_test}.c test_pack_builder.c)
    target_link_libraries(${player_test} PRIVATE skr PkgConfig::STB PkgConfig::ZSTD ${SKELCONV_LIBM})
    target_compile_definitions(${player_test} PRIVATE _POSIX_C_SOURCE=200809L)
    skelconv_warnings(${player_test})
    add_dependencies(${player_test} player)
    add_test(NAME ${player_test} COMMAND ${player_display} $<TARGET_FILE:${player_test}>
             $<TARGET_FILE:player> ${player_work}/${player_test})
  endforeach()
  # test_player_gif reads the GIFs back with giflib.
  if(NOT TARGET PkgConfig::GIF)
    pkg_check_modules(GIF REQUIRED IMPORTED_TARGET libgif)
  endif()
  target_link_libraries(test_player_gif PRIVATE PkgConfig::GIF)
  add_test(NAME test_player_mesh COMMAND ${player_display} $<TARGET_FILE:test_player_mesh>
           $<TARGET_FILE:player> ${player_skelconv} ${player_work}/mesh ${player_sample}
           ${CMAKE_SOURCE_DIR}/assets/maps ${CMAKE_SOURCE_DIR}/baked/sample.pack)
  set_tests_properties(test_player test_player_seed test_player_cli test_player_dq test_player_hud
                       test_player_up test_player_gif test_player_mesh PROPERTIES
    ENVIRONMENT "SKELCONV_SOURCE_DIR=${CMAKE_SOURCE_DIR};SKELCONV_SEED_DIR=${SKELCONV_SEED_DIR};LIBGL_ALWAYS_SOFTWARE=1"
    SKIP_RETURN_CODE 77)
  # END player tests
endif()

# BEGIN hostile input tests
# Hostile models, motions, maps and packs through the binary
# (test_malformed), outputs that are never lost or half-written
# (test_output_safety), and valgrind runs of skelconv and the player, label
# "valgrind" (skip them with `ctest -LE valgrind`; they SKIP without
# valgrind). The player's run suppresses Mesa/LLVM internals only
# (valgrind.supp).
if(SKELCONV_BUILD_CONVERTER)
  foreach(hostile_test test_malformed test_output_safety)
    add_executable(${hostile_test} ${hostile_test}.c)
    target_link_libraries(${hostile_test} PRIVATE skr)
    skelconv_warnings(${hostile_test})
    add_dependencies(${hostile_test} skelconv)
    if(hostile_test STREQUAL test_malformed)
      target_sources(${hostile_test} PRIVATE test_pack_builder.c)
    endif()
    add_test(NAME ${hostile_test} COMMAND ${hostile_test} $<TARGET_FILE:skelconv>)
    set_tests_properties(${hostile_test} PROPERTIES
      ENVIRONMENT "SKELCONV_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
      LABELS "hostile" SKIP_RETURN_CODE 77)
  endforeach()
endif()

find_program(SKELCONV_VALGRIND valgrind)
set(valgrind_work ${CMAKE_BINARY_DIR}/valgrind-tests)
file(MAKE_DIRECTORY ${valgrind_work})
set(valgrind_flags -q --leak-check=full --errors-for-leak-kinds=definite --keep-debuginfo=yes
    --suppressions=${CMAKE_CURRENT_SOURCE_DIR}/valgrind.supp)
set(valgrind_sample ${CMAKE_SOURCE_DIR}/assets/sample)
set(valgrind_tests "")
if(TARGET skelconv)
  list(APPEND valgrind_tests valgrind_skelconv_bake valgrind_skelconv_dump
       valgrind_skelconv_pose valgrind_skelconv_error valgrind_skelconv_suggest)
endif()
if(TARGET player)
  list(APPEND valgrind_tests valgrind_player_screenshot)
endif()
foreach(vg_test ${valgrind_tests})
  if(NOT SKELCONV_VALGRIND)
    add_test(NAME ${vg_test} COMMAND sh -c "echo 'SKIP: valgrind not found'; exit 77")
  endif()
endforeach()
if(SKELCONV_VALGRIND AND TARGET skelconv)
  add_test(NAME valgrind_skelconv_bake
           COMMAND ${SKELCONV_VALGRIND} ${valgrind_flags} --error-exitcode=1
                   $<TARGET_FILE:skelconv> ${valgrind_sample}/sample.x
                   --anim ${valgrind_sample}/sample_walk.bvh
                   --map ${CMAKE_SOURCE_DIR}/assets/maps/sample.json
                   -o ${valgrind_work}/sample.pack)
  add_test(NAME valgrind_skelconv_suggest
           COMMAND ${SKELCONV_VALGRIND} ${valgrind_flags} --error-exitcode=1
                   $<TARGET_FILE:skelconv> --suggest-map ${valgrind_sample}/sample.x
                   ${valgrind_sample}/sample_walk.bvh -v -o ${valgrind_work}/suggested.json)
  add_test(NAME valgrind_skelconv_dump
           COMMAND ${SKELCONV_VALGRIND} ${valgrind_flags} --error-exitcode=1
                   $<TARGET_FILE:skelconv> --dump ${CMAKE_SOURCE_DIR}/baked/sample.pack --json)
  add_test(NAME valgrind_skelconv_pose
           COMMAND ${SKELCONV_VALGRIND} ${valgrind_flags} --error-exitcode=1
                   $<TARGET_FILE:skelconv> --dump ${CMAKE_SOURCE_DIR}/baked/sample.pack
                   --pose wave@0.5)
  # A failed bake must free everything too: skelconv exits 1, valgrind 99.
  add_test(NAME valgrind_skelconv_error
           COMMAND sh -c "\"$0\" \"$@\"; test $? -eq 1" ${SKELCONV_VALGRIND} ${valgrind_flags}
                   --error-exitcode=99 $<TARGET_FILE:skelconv>
                   ${CMAKE_CURRENT_SOURCE_DIR}/malformed/nan_key.x
                   -o ${valgrind_work}/never-written.pack)
endif()
if(SKELCONV_VALGRIND AND TARGET player)
  find_program(SKELCONV_XVFB_RUN xvfb-run)
  if(SKELCONV_XVFB_RUN)
    set(vg_display ${SKELCONV_XVFB_RUN} -a -s "-screen 0 1280x1024x24")
  else()
    set(vg_display "")
  endif()
  add_test(NAME valgrind_player_screenshot
           COMMAND ${vg_display} ${SKELCONV_VALGRIND} ${valgrind_flags} --error-exitcode=1
                   $<TARGET_FILE:player> ${CMAKE_SOURCE_DIR}/baked/sample.pack
                   --screenshot ${valgrind_work}/sample.png --size 160x120)
endif()
foreach(vg_test ${valgrind_tests})
  set_tests_properties(${vg_test} PROPERTIES LABELS "valgrind" SKIP_RETURN_CODE 77
                       ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1")
endforeach()
# END hostile input tests
