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
# END runtime tests

# ---- runtime pose tests: blending, skinning, root motion ----
# BEGIN pose tests
skelconv_test(test_blend)
skelconv_test(test_skin)
skelconv_test(test_root_motion)
# END pose tests

if(SKELCONV_BUILD_CONVERTER)
  # ---- converter tests ----
  # BEGIN converter tests
  skelconv_test(test_process)
  target_link_libraries(test_process PRIVATE skc_core)
  skelconv_test(test_resample)
  target_link_libraries(test_resample PRIVATE skc_core)
  # test_import also reads $SKELCONV_SEED_DIR and assets/sample when present.
  skelconv_test(test_import)
  target_link_libraries(test_import PRIVATE skc_import skc_core)
  # END converter tests

  # BEGIN retarget tests
  skelconv_test(test_map)
  target_link_libraries(test_map PRIVATE skc_core)
  # test_retarget also runs assets/maps/sample.json through the importer.
  skelconv_test(test_retarget)
  target_link_libraries(test_retarget PRIVATE skc_import skc_core)
  # END retarget tests

  # ---- CLI and seed-asset tests ----
  # BEGIN cli tests
  skelconv_test(test_write)
  target_link_libraries(test_write PRIVATE skc_core)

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
endif()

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
  foreach(player_test test_player test_player_seed test_player_cli)
    add_executable(${player_test} ${player_test}.c)
    target_link_libraries(${player_test} PRIVATE skr PkgConfig::STB m)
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
  set_tests_properties(test_player test_player_seed test_player_cli PROPERTIES
    ENVIRONMENT "SKELCONV_SOURCE_DIR=${CMAKE_SOURCE_DIR};SKELCONV_SEED_DIR=${SKELCONV_SEED_DIR};LIBGL_ALWAYS_SOFTWARE=1"
    SKIP_RETURN_CODE 77)
  # END player tests
endif()
