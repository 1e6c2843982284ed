# What "runtime-only" means: a program linked with the runtime library skr
# alone needs libc, libm, libzstd and libmeshoptimizer (its decoders, for
# 2.0 mesh streams) and nothing else: no assimp, cJSON, GLFW, GL or stb.
# ctest runs this on test_pack (a runtime test) in every build:
#   cmake -DREADELF=... -DPROGRAM=... -P check_runtime_deps.cmake
execute_process(COMMAND ${READELF} -d ${PROGRAM} OUTPUT_VARIABLE dynamic RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "readelf -d ${PROGRAM} failed")
endif()
string(REGEX MATCHALL "Shared library: \\[[^]]+\\]" needed "${dynamic}")
# (The sanitizer runtimes of an ASan or UBSan build are allowed too.)
set(allowed "^(libc|libm|libzstd|libmeshoptimizer|ld-linux[-a-z0-9_]*|libasan|libubsan|liblsan)\\.so")
set(count 0)
foreach(entry ${needed})
  string(REGEX REPLACE "Shared library: \\[([^]]+)\\]" "\\1" lib "${entry}")
  math(EXPR count "${count} + 1")
  if(NOT lib MATCHES "${allowed}")
    message(FATAL_ERROR "${PROGRAM} needs ${lib}; the runtime may need only libc, libm, "
                        "libzstd and libmeshoptimizer")
  endif()
  message(STATUS "needs ${lib}")
endforeach()
if(count EQUAL 0)
  message(FATAL_ERROR "no shared libraries found in ${PROGRAM}; is it dynamically linked?")
endif()
message(STATUS "runtime_deps: ${count} libraries, all allowed")
