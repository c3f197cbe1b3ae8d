file(GLOB CABIN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_cabin ${CABIN_TEST_SOURCES})
target_link_libraries(test_cabin PRIVATE mdp_plugins_all GTest::gtest_main)
target_compile_definitions(test_cabin PRIVATE MDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MDP_FAN_NOISE="$<TARGET_FILE:mdp_fan_noise>")  # the example plugin (examples/cabin/fan-noise.yaml)
add_dependencies(test_cabin mdp_fan_noise)
gtest_discover_tests(test_cabin DISCOVERY_TIMEOUT 60)
