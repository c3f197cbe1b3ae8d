file(GLOB CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_core ${CORE_TEST_SOURCES})
target_link_libraries(test_core PRIVATE mdp_plugins_all GTest::gtest_main)
target_compile_definitions(test_core PRIVATE MDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MDP_BINARY="$<TARGET_FILE:mdp>"
  MDP_FAN_NOISE="$<TARGET_FILE:mdp_fan_noise>")
add_dependencies(test_core mdp_fan_noise)
gtest_discover_tests(test_core DISCOVERY_TIMEOUT 60 PROPERTIES LABELS threaded)
