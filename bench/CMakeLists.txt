# Runtime benchmark: `cmake --build BUILD --target bench` builds and runs it,
# then times the player on the sample (headless, under xvfb-run) when the
# player, the sample pack and xvfb-run are there.
# Figures are only meaningful in an optimised build (the default
# RelWithDebInfo gives -O2); the bench itself is always built with -O2.

add_executable(bench_runtime bench_runtime.c)
target_link_libraries(bench_runtime PRIVATE skr)
skelconv_warnings(bench_runtime)
if(NOT MSVC)
  target_compile_options(bench_runtime PRIVATE -O2)
endif()

# Synthetic packs (and the load figures when baked/sample.pack is absent)
# come from the test-only pack builder.
target_sources(bench_runtime PRIVATE ${CMAKE_SOURCE_DIR}/tests/test_pack_builder.c)
target_include_directories(bench_runtime PRIVATE ${CMAKE_SOURCE_DIR}/tests)

# Player frame time: 300 headless frames of the sample, GPU and CPU
# skinning. Under Xvfb, Mesa draws with llvmpipe, a software rasteriser, so
# these are CPU figures; the player says so in its output.
set(bench_sample ${CMAKE_SOURCE_DIR}/baked/sample.pack)
find_program(SKELCONV_XVFB_RUN xvfb-run)
set(bench_player_commands)
if(TARGET player AND SKELCONV_XVFB_RUN AND EXISTS ${bench_sample})
  foreach(bench_mode gpu cpu)
    set(bench_flags --bench-frames 300)
    if(bench_mode STREQUAL "cpu")
      list(APPEND bench_flags --cpu-skinning)
    endif()
    list(APPEND bench_player_commands
      COMMAND ${SKELCONV_XVFB_RUN} -a -s "-screen 0 1280x1024x24"
              $<TARGET_FILE:player> ${bench_sample} ${bench_flags})
  endforeach()
  set(bench_player_depends player)
else()
  if(NOT TARGET player)
    set(bench_why "the player is not built")
  elseif(NOT SKELCONV_XVFB_RUN)
    set(bench_why "xvfb-run was not found")
  else()
    set(bench_why "${bench_sample} does not exist")
  endif()
  list(APPEND bench_player_commands
    COMMAND ${CMAKE_COMMAND} -E echo "player frame time: not measured: ${bench_why}")
  set(bench_player_depends)
endif()

add_custom_target(bench
  COMMAND ${CMAKE_COMMAND} -E env SKELCONV_SOURCE_DIR=${CMAKE_SOURCE_DIR} $<TARGET_FILE:bench_runtime>
  ${bench_player_commands}
  DEPENDS bench_runtime ${bench_player_depends}
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  USES_TERMINAL
  VERBATIM
  COMMENT "Running the runtime bench")

# A measuring tool for docs/compression.md: decodes gltfpack's compressed
# glb output so bench/gltf_anim_error.py can measure it (needs cJSON and
# meshoptimizer, which the converter build has anyway).
if(SKELCONV_BUILD_CONVERTER)
  add_executable(gltf_unmeshopt gltf_unmeshopt.c)
  target_link_libraries(gltf_unmeshopt PRIVATE PkgConfig::CJSON meshoptimizer::meshoptimizer)
  skelconv_warnings(gltf_unmeshopt)

  # The baseline bench/bake_time.sh measures bakes against: assimp's own
  # aiImportFile of the same files.
  add_executable(bench_import bench_import.c)
  target_link_libraries(bench_import PRIVATE PkgConfig::ASSIMP)
  skelconv_warnings(bench_import)
  if(NOT MSVC)
    target_compile_options(bench_import PRIVATE -O2)
  endif()
endif()
