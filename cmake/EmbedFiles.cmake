# daf_embed_files(OUT NAMESPACE FUNCTION FILES...): a build step that writes
# OUT, a C++ source defining `const std::map<std::string, std::string>&
# NAMESPACE::FUNCTION()` (each file's bytes by its name), again whenever a
# file changes (embed_files.cmake does the writing).
function(daf_embed_files out namespace function)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out} "-DFILES=${ARGN}" -DNAMESPACE=${namespace} -DFUNCTION=${function}
            -P ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake
    DEPENDS ${ARGN} ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake
    COMMENT "embedding ${namespace}::${function}()" VERBATIM)
endfunction()
