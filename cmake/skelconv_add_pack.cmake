# skelconv_add_pack(<target> OUTPUT <pack> INPUT <model> [ARGS <arg>...])
#
# Bakes <model> into <pack> with skelconv (the target skelconv::skelconv)
# as part of the build: a custom command with a DEPFILE, so the pack is
# re-baked when any file the bake read changes (the model, its textures,
# every --anim and --map in ARGS), or when a texture it looked for and did
# not find appears, and not otherwise; and a target <target>, built by
# default, that depends on it. Packs of different targets bake in parallel.
#
#   OUTPUT  the pack; relative to the current binary directory
#   INPUT   the model; relative to the current source directory
#   ARGS    more skelconv arguments (--anim FILE, --map MAP.json, --rate HZ,
#           ...); they run in the current source directory, so relative
#           paths in them are relative to it too
#
# The depfile sits next to the pack (<pack>.d). DEPFILE needs the Ninja
# generator, or CMake 3.20 or later with the Makefile generators; the
# function sets policy CMP0116 for its command, so the depfile's absolute
# paths are what both expect.
function(skelconv_add_pack target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "OUTPUT;INPUT" "ARGS")
  if(NOT arg_OUTPUT OR NOT arg_INPUT)
    message(FATAL_ERROR "skelconv_add_pack(${target}): OUTPUT and INPUT are required")
  endif()
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "skelconv_add_pack(${target}): unknown arguments "
                        "'${arg_UNPARSED_ARGUMENTS}' (more skelconv arguments go after ARGS)")
  endif()
  if(NOT TARGET skelconv::skelconv)
    message(FATAL_ERROR "skelconv_add_pack(${target}): no skelconv::skelconv target "
                        "(skelconv was built or installed without the converter)")
  endif()
  get_filename_component(out "${arg_OUTPUT}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
  get_filename_component(in "${arg_INPUT}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  set(depfile "${out}.d")
  set(depfile_args)
  if(CMAKE_GENERATOR MATCHES "Ninja" OR NOT CMAKE_VERSION VERSION_LESS 3.20)
    set(depfile_args DEPFILE "${depfile}")
  else()
    message(WARNING "skelconv_add_pack(${target}): this generator needs CMake 3.20 for "
                    "DEPFILE; ${out} is re-baked only when ${in} changes")
  endif()
  if(POLICY CMP0116)
    cmake_policy(PUSH)
    cmake_policy(SET CMP0116 NEW)
  endif()
  add_custom_command(
    OUTPUT "${out}"
    COMMAND skelconv::skelconv "${in}" ${arg_ARGS} -o "${out}" --depfile "${depfile}" -q
    DEPENDS "${in}" skelconv::skelconv
    ${depfile_args}
    WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
    COMMENT "Baking ${arg_OUTPUT}"
    VERBATIM)
  if(POLICY CMP0116)
    cmake_policy(POP)
  endif()
  add_custom_target(${target} ALL DEPENDS "${out}")
endfunction()
