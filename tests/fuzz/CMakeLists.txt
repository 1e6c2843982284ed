# Fuzz targets (../../docs/fuzzing.md).
#
# With SKELCONV_BUILD_TESTS every entry point gets a plain replay driver
# (fuzz_replay.c) that runs the corpus and every regression input in each
# ctest run, with any compiler. With SKELCONV_BUILD_FUZZ (clang only) the
# same entry points are also linked against libFuzzer; build them with the
# `fuzz` preset or scripts/fuzz.sh, which compile the libraries with
# coverage and sanitizers too (-fsanitize=fuzzer-no-link,address,undefined).

set(fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(fuzz_targets fuzz_pack_load)
if(TARGET skc_core)
  list(APPEND fuzz_targets fuzz_roundtrip)
endif()

function(skelconv_fuzz_link target entry)
  if(entry STREQUAL "fuzz_roundtrip")
    target_link_libraries(${target} PRIVATE skc_core skr)
  else()
    target_link_libraries(${target} PRIVATE skr)
  endif()
  # tests/ for the helpers the tests share (test_alloc.h).
  target_include_directories(${target} PRIVATE ${fuzz_dir} ${CMAKE_SOURCE_DIR}/tests)
  skelconv_warnings(${target})
endfunction()

if(SKELCONV_BUILD_TESTS)
  foreach(entry ${fuzz_targets})
    string(REPLACE "fuzz_" "" short ${entry})
    add_executable(fuzz_replay_${short} ${fuzz_dir}/fuzz_replay.c ${fuzz_dir}/${entry}.c)
    skelconv_fuzz_link(fuzz_replay_${short} ${entry})
    # The corpus and regressions, each input also mutated deterministically.
    add_test(NAME fuzz_replay_${short}
             COMMAND fuzz_replay_${short} --mutate 200
                     ${fuzz_dir}/corpus/${short} ${fuzz_dir}/regressions/${short})
    set_tests_properties(fuzz_replay_${short} PROPERTIES LABELS "fuzz;replay")
  endforeach()

  # Every single-byte change and every truncation of baked/sample.pack.
  add_executable(test_pack_every_byte ${fuzz_dir}/test_pack_every_byte.c
                 ${CMAKE_SOURCE_DIR}/tests/test_pack_builder.c)
  target_link_libraries(test_pack_every_byte PRIVATE skr)
  skelconv_warnings(test_pack_every_byte)
  add_test(NAME test_pack_every_byte COMMAND test_pack_every_byte
           ${CMAKE_SOURCE_DIR}/baked/sample.pack)
  # The same over baked/sample-2.0.pack: quantised, meshopt-coded meshes
  # and compressed clips, the sample's wave and its retargeted walk.
  add_test(NAME test_pack_every_byte_2_0 COMMAND test_pack_every_byte
           ${CMAKE_SOURCE_DIR}/baked/sample-2.0.pack)
  # And over baked/sample-2.1.pack, whose clip tracks have width shifts.
  add_test(NAME test_pack_every_byte_2_1 COMMAND test_pack_every_byte
           ${CMAKE_SOURCE_DIR}/baked/sample-2.1.pack)
  # And over baked/sample-2.2.pack, whose CLIP section has the compact track table.
  add_test(NAME test_pack_every_byte_2_2 COMMAND test_pack_every_byte
           ${CMAKE_SOURCE_DIR}/baked/sample-2.2.pack)
  set_tests_properties(test_pack_every_byte test_pack_every_byte_2_0 test_pack_every_byte_2_1
                       test_pack_every_byte_2_2
                       PROPERTIES
                       SKIP_RETURN_CODE 77)

  # Writes the synthetic seeds of corpus/pack_load (run by hand; see
  # docs/fuzzing.md). Not a test.
  add_executable(fuzz_make_seeds ${fuzz_dir}/fuzz_make_seeds.c
                 ${CMAKE_SOURCE_DIR}/tests/test_pack_builder.c)
  target_link_libraries(fuzz_make_seeds PRIVATE skr)
  target_include_directories(fuzz_make_seeds PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  skelconv_warnings(fuzz_make_seeds)
endif()

if(SKELCONV_BUILD_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SKELCONV_BUILD_FUZZ needs clang (libFuzzer); configure with "
                        "-DCMAKE_C_COMPILER=clang or use scripts/fuzz.sh")
  endif()
  foreach(entry ${fuzz_targets})
    add_executable(${entry} ${fuzz_dir}/${entry}.c)
    skelconv_fuzz_link(${entry} ${entry})
    target_compile_definitions(${entry} PRIVATE SKELCONV_LIBFUZZER=1)
    target_compile_options(${entry} PRIVATE -fsanitize=fuzzer,address,undefined
                           -fno-sanitize-recover=all)
    target_link_options(${entry} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
endif()
