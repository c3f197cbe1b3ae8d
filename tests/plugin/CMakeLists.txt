add_executable(test_plugin test_out_of_tree_plugin.cpp)
target_link_libraries(test_plugin PRIVATE mdp_plugins_all GTest::gtest_main)
target_compile_definitions(test_plugin PRIVATE MDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MDP_BUILD_DIR="${CMAKE_BINARY_DIR}"
  MDP_CMAKE="${CMAKE_COMMAND}")
gtest_discover_tests(test_plugin DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
