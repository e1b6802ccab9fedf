# The agent: cost grid, path planners (grid A*, OMPL), path following, the
# uncertainty-aware search policy (no DDS), and the agent process.
add_library(daf_agent_lib src/cost_grid.cpp src/grid_astar.cpp src/ompl_planner.cpp src/path_follower.cpp src/search_policy.cpp src/object_belief.cpp
            src/belief_search.cpp)
target_include_directories(daf_agent_lib PUBLIC include)
target_include_directories(daf_agent_lib SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
target_link_libraries(daf_agent_lib PUBLIC Eigen3::Eigen daf_geometry daf_taxonomy PRIVATE ${OMPL_LIBRARIES} opencv_core opencv_imgproc daf_warnings)

# The agent library's inputs from their messages (the agent process and eval-nav).
add_library(daf_agent_messages src/from_messages.cpp)
target_link_libraries(daf_agent_messages PUBLIC daf_agent_lib daf_msgs PRIVATE daf_warnings)

add_library(daf_agent_node agent_node.cpp)
target_include_directories(daf_agent_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_agent_node PUBLIC daf_runtime daf_agent_lib daf_agent_messages PRIVATE daf_warnings)
target_compile_definitions(daf_agent_node PRIVATE DAF_MODELS_DIR="${DAF_SOURCE_DIR}/models" DAF_SIM_CONFIG_DIR="${DAF_SOURCE_DIR}/config/sim")
add_executable(daf_agent agent_main.cpp)
target_link_libraries(daf_agent PRIVATE daf_agent_node daf_warnings)
