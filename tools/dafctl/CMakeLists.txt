# The launcher library (no DDS), the topic tools, and the dafctl executable.
add_library(daf_launch launch_file.cpp supervisor.cpp shm_cleanup.cpp dds_flags.cpp)
target_include_directories(daf_launch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_launch PUBLIC daf_runtime PRIVATE daf_warnings)

add_library(daf_topic_tools topic_tools.cpp)
target_include_directories(daf_topic_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_topic_tools PUBLIC daf_runtime PRIVATE daf_warnings)

add_library(daf_sim_commands sim_commands.cpp)
target_include_directories(daf_sim_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_sim_commands PUBLIC CLI11::CLI11 PRIVATE daf_sim daf_sim_bridge_node daf_audio daf_runtime opencv_imgcodecs opencv_imgproc daf_warnings)
target_compile_definitions(daf_sim_commands PRIVATE DAF_SIM_CONFIG_DIR="${DAF_SOURCE_DIR}/config/sim")

add_library(daf_audio_commands audio_commands.cpp)
target_include_directories(daf_audio_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_audio_commands PUBLIC CLI11::CLI11 PRIVATE daf_audio daf_runtime daf_warnings)

add_library(daf_model_commands model_commands.cpp)
target_include_directories(daf_model_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_model_commands PUBLIC CLI11::CLI11 PRIVATE daf_model daf_sim daf_geometry daf_runtime daf_warnings)
target_compile_definitions(daf_model_commands PRIVATE DAF_SIM_CONFIG_DIR="${DAF_SOURCE_DIR}/config/sim")

add_library(daf_vision_commands vision_commands.cpp)
target_include_directories(daf_vision_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_vision_commands PUBLIC CLI11::CLI11 PRIVATE daf_vision daf_sim daf_audio daf_runtime daf_warnings)
target_compile_definitions(daf_vision_commands PRIVATE DAF_SIM_CONFIG_DIR="${DAF_SOURCE_DIR}/config/sim")

add_library(daf_nav_commands nav_commands.cpp)
target_include_directories(daf_nav_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_nav_commands PUBLIC CLI11::CLI11 PRIVATE daf_launch daf_agent_lib daf_runtime daf_audio opencv_imgcodecs opencv_imgproc daf_warnings)
target_compile_definitions(daf_nav_commands PRIVATE DAF_SOURCE_DIR="${DAF_SOURCE_DIR}")

add_library(daf_bag bag_file.cpp)
target_include_directories(daf_bag PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_bag PRIVATE sqlite3 daf_warnings)

add_library(daf_bag_commands bag_commands.cpp)
target_include_directories(daf_bag_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_bag_commands PRIVATE daf_bag daf_runtime daf_warnings)

add_library(daf_security_commands security_commands.cpp)
target_include_directories(daf_security_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_security_commands PUBLIC CLI11::CLI11 PRIVATE daf_launch daf_runtime daf_warnings)
target_compile_definitions(daf_security_commands PRIVATE DAF_SOURCE_DIR="${DAF_SOURCE_DIR}")

add_library(daf_conform_commands conform_commands.cpp)
target_include_directories(daf_conform_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_conform_commands PUBLIC CLI11::CLI11 PRIVATE daf_launch daf_runtime nlohmann_json::nlohmann_json daf_warnings)

add_executable(dafctl main.cpp)
target_link_libraries(dafctl PRIVATE daf_conform_commands daf_security_commands daf_launch daf_topic_tools daf_sim_commands daf_audio_commands daf_model_commands daf_vision_commands daf_nav_commands daf_bag_commands daf_runtime CLI11::CLI11 daf_warnings)
