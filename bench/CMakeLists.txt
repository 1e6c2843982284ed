# Runtime benchmark: `cmake --build BUILD --target bench` builds and runs it.
# Figures are only meaningful in an optimised build (the default
# RelWithDebInfo gives -O2); the bench itself is always built with -O2.

add_executable(bench_runtime bench_runtime.c)
target_link_libraries(bench_runtime PRIVATE skr)
skelconv_warnings(bench_runtime)
if(NOT MSVC)
  target_compile_options(bench_runtime PRIVATE -O2)
endif()

# The load figures fall back to a synthetic pack from the test-only builder
# when baked/sample.pack is absent.
if(EXISTS ${CMAKE_SOURCE_DIR}/tests/test_pack_builder.c)
  target_sources(bench_runtime PRIVATE ${CMAKE_SOURCE_DIR}/tests/test_pack_builder.c)
  target_include_directories(bench_runtime PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(bench_runtime PRIVATE SKR_BENCH_HAVE_BUILDER)
endif()

add_custom_target(bench
  COMMAND ${CMAKE_COMMAND} -E env SKELCONV_SOURCE_DIR=${CMAKE_SOURCE_DIR} $<TARGET_FILE:bench_runtime>
  DEPENDS bench_runtime
  USES_TERMINAL
  COMMENT "Running the runtime bench")
