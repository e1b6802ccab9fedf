# Message types: fastddsgen generates C++ into the build tree at build time,
# and again whenever an .idl changes. Nothing generated is committed.
file(GLOB DAF_IDL_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.idl)
set(DAF_IDL_FILES ${DAF_IDL_FILES} PARENT_SCOPE)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/daf_msgs)

set(gen_sources)
set(gen_outputs)
foreach(idl ${DAF_IDL_FILES})
  get_filename_component(stem ${idl} NAME_WE)
  list(APPEND gen_outputs ${gen_dir}/${stem}.h ${gen_dir}/${stem}PubSubTypes.h)
  list(APPEND gen_sources ${gen_dir}/${stem}.cxx ${gen_dir}/${stem}PubSubTypes.cxx)
endforeach()
# One fastddsgen run for all files: parallel runs race on their temporary
# preprocessor output. Any .idl change regenerates all (includes make them depend).
add_custom_command(
  OUTPUT ${gen_sources} ${gen_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${FASTDDSGEN} -replace -d ${gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${DAF_IDL_FILES}
  DEPENDS ${DAF_IDL_FILES}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "fastddsgen: generating C++ for the message types"
  VERBATIM)

add_library(daf_msgs ${gen_sources})
target_include_directories(daf_msgs PUBLIC ${CMAKE_CURRENT_BINARY_DIR} ${gen_dir})
target_link_libraries(daf_msgs PUBLIC fastrtps fastcdr)

# The IDL as text (daf/idl_text.hpp), embedded at build time: the schemas of MCAP files and of the Foxglove bridge.
include(${CMAKE_CURRENT_LIST_DIR}/../cmake/EmbedFiles.cmake)
set(idl_embedded ${CMAKE_CURRENT_BINARY_DIR}/idl_files.cpp)
daf_embed_files(${idl_embedded} daf::idl files ${DAF_IDL_FILES})
add_library(daf_idl_text idl_text.cpp ${idl_embedded})
target_include_directories(daf_idl_text PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(daf_idl_text PRIVATE daf_warnings)
