# The thin typed layer over Fast DDS that every process uses.
add_library(daf_runtime
  src/node.cpp
  src/endpoint.cpp
  src/message_validation.cpp
  src/component.cpp
  src/security.cpp
  src/message_json.cpp
  src/domain_lease.cpp
  src/free_memory.cpp)
target_include_directories(daf_runtime PUBLIC include)
# Every frame's and map's values are checked on receipt: vectorised loops.
set_source_files_properties(src/message_validation.cpp PROPERTIES COMPILE_OPTIONS "-O3")
target_link_libraries(daf_runtime
  PUBLIC daf_config daf_msgs fastrtps yaml-cpp spdlog::spdlog nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE CLI11::CLI11 daf_taxonomy daf_warnings)
target_compile_definitions(daf_runtime PRIVATE
  DAF_DEFAULT_QOS_FILE="${DAF_SOURCE_DIR}/config/qos/daf_qos.xml")
