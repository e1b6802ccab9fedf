# The launcher library (no DDS), the topic tools, and the dafctl executable.
add_library(daf_launch launch_file.cpp topic_graph.cpp supervisor.cpp shm_cleanup.cpp dds_flags.cpp)
target_include_directories(daf_launch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_launch PUBLIC daf_runtime PRIVATE daf_warnings)

# The comma-separated option values every command family parses.
add_library(daf_arg_lists arg_lists.cpp)
target_include_directories(daf_arg_lists PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_arg_lists PRIVATE daf_config daf_warnings)

# The command families (command_family.hpp): object libraries, so that each
# one's self-registration is linked into dafctl whatever references it.
add_library(daf_command_family command_family.cpp)
target_include_directories(daf_command_family PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_command_family PUBLIC CLI11::CLI11 PRIVATE daf_warnings)

add_library(daf_launch_commands OBJECT launch_commands.cpp)
target_link_libraries(daf_launch_commands PRIVATE daf_command_family daf_launch daf_runtime daf_warnings)

add_library(daf_topic_commands OBJECT topic_commands.cpp)
target_link_libraries(daf_topic_commands PRIVATE daf_command_family daf_topic_tools daf_launch daf_runtime daf_warnings)

add_library(daf_topic_tools topic_tools.cpp)
target_include_directories(daf_topic_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_topic_tools PUBLIC daf_runtime PRIVATE daf_warnings)

add_library(daf_sim_commands OBJECT sim_commands.cpp)
target_include_directories(daf_sim_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_sim_commands PUBLIC CLI11::CLI11 PRIVATE daf_command_family daf_arg_lists daf_evaluation daf_sim daf_sim_bridge_node daf_audio daf_io daf_runtime opencv_imgcodecs opencv_imgproc daf_warnings)
target_compile_definitions(daf_sim_commands PRIVATE DAF_SIM_CONFIG_DIR="${DAF_SOURCE_DIR}/config/sim")

add_library(daf_audio_commands OBJECT audio_commands.cpp)
target_include_directories(daf_audio_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_audio_commands PUBLIC CLI11::CLI11 PRIVATE daf_command_family daf_audio daf_runtime daf_warnings)

add_library(daf_model_commands OBJECT model_commands.cpp)
target_include_directories(daf_model_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_model_commands PUBLIC CLI11::CLI11 PRIVATE daf_command_family daf_arg_lists daf_model daf_sim daf_geometry daf_io daf_runtime daf_warnings)
target_compile_definitions(daf_model_commands PRIVATE DAF_SIM_CONFIG_DIR="${DAF_SOURCE_DIR}/config/sim")

add_library(daf_vision_commands OBJECT vision_commands.cpp)
target_include_directories(daf_vision_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_vision_commands PUBLIC CLI11::CLI11 PRIVATE daf_command_family daf_vision daf_sim daf_io daf_runtime daf_warnings)
target_compile_definitions(daf_vision_commands PRIVATE DAF_SIM_CONFIG_DIR="${DAF_SOURCE_DIR}/config/sim")

# An evaluation's figures, table, the merge of its shards and its parts side
# by side (no DDS).
add_library(daf_evaluation evaluation.cpp eval_jobs.cpp)
target_include_directories(daf_evaluation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_evaluation PUBLIC nlohmann_json::nlohmann_json PRIVATE daf_sim daf_episode_metrics daf_config daf_io daf_warnings)

add_library(daf_nav_commands OBJECT nav_commands.cpp)
target_include_directories(daf_nav_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_nav_commands PUBLIC CLI11::CLI11 PRIVATE daf_command_family daf_arg_lists daf_launch daf_agent_lib daf_agent_messages daf_evaluation daf_sim daf_runtime daf_io opencv_imgcodecs opencv_imgproc daf_warnings)
target_compile_definitions(daf_nav_commands PRIVATE DAF_SOURCE_DIR="${DAF_SOURCE_DIR}")

# Recordings (no DDS): rosbag2's SQLite layout and MCAP.
add_library(daf_bag recording.cpp bag_file.cpp mcap_file.cpp)
target_include_directories(daf_bag PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_bag PRIVATE sqlite3 z daf_warnings)

add_library(daf_bag_commands OBJECT bag_commands.cpp)
target_include_directories(daf_bag_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_bag_commands PRIVATE daf_command_family daf_arg_lists daf_launch daf_bag daf_idl_text daf_io daf_runtime nlohmann_json::nlohmann_json daf_warnings)

# The Foxglove WebSocket server (Boost.Beast) and the views in Foxglove's schemas (no DDS).
add_library(daf_foxglove foxglove_server.cpp foxglove_views.cpp)
target_include_directories(daf_foxglove PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_foxglove PUBLIC daf_msgs PRIVATE nlohmann_json::nlohmann_json daf_taxonomy Threads::Threads daf_warnings)
# The live web view (tools/web), embedded so that dafctl serves it from anywhere.
include(${CMAKE_SOURCE_DIR}/cmake/EmbedFiles.cmake)
file(GLOB DAF_WEB_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tools/web/*)
set(web_embedded ${CMAKE_CURRENT_BINARY_DIR}/web_files.cpp)
daf_embed_files(${web_embedded} daf::web files ${DAF_WEB_FILES})
add_library(daf_foxglove_commands OBJECT foxglove_commands.cpp ${web_embedded})
target_link_libraries(daf_foxglove_commands PRIVATE daf_command_family daf_arg_lists daf_foxglove daf_idl_text daf_io daf_runtime nlohmann_json::nlohmann_json daf_warnings)

add_library(daf_security_commands OBJECT security_commands.cpp)
target_include_directories(daf_security_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_security_commands PUBLIC CLI11::CLI11 PRIVATE daf_command_family daf_launch daf_runtime daf_warnings)
target_compile_definitions(daf_security_commands PRIVATE DAF_SOURCE_DIR="${DAF_SOURCE_DIR}")

add_library(daf_conform_commands OBJECT conform_commands.cpp)
target_include_directories(daf_conform_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_conform_commands PUBLIC CLI11::CLI11 PRIVATE daf_command_family daf_launch daf_runtime nlohmann_json::nlohmann_json daf_warnings)

add_executable(dafctl main.cpp)
target_link_libraries(dafctl PRIVATE daf_command_family daf_launch_commands daf_topic_commands daf_bag_commands daf_foxglove_commands daf_security_commands
  daf_sim_commands daf_conform_commands daf_audio_commands daf_model_commands daf_vision_commands daf_nav_commands
  daf_launch daf_runtime CLI11::CLI11 daf_warnings)
