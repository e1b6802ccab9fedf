# daf_embed_files(OUT NAMESPACE FUNCTION FILES...): a build step that writes
# OUT, a C++ source defining `const std::map<std::string, std::string>&
# NAMESPACE::FUNCTION()` (each file's bytes by its name), again whenever a
# file changes (embed_files.cmake, beside this file, does the writing).
# Included where it is used (idl/, tools/dafctl/), so that a project that
# takes idl/ alone (tests/fuzz) has it too.
include_guard(GLOBAL)
function(daf_embed_files out namespace function)
  set(script ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/embed_files.cmake)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out} "-DFILES=${ARGN}" -DNAMESPACE=${namespace} -DFUNCTION=${function}
            -P ${script}
    DEPENDS ${ARGN} ${script}
    COMMENT "embedding ${namespace}::${function}()" VERBATIM)
endfunction()
