# Process-level reliability tests (issue 7): kill and resume, corrupt files, determinism, tuning.
file(GLOB RELIABILITY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_reliability ${RELIABILITY_SOURCES})
target_link_libraries(test_reliability PRIVATE mdp_plugins_all GTest::gtest_main)
target_compile_definitions(test_reliability PRIVATE MDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MDP_BINARY="$<TARGET_FILE:mdp>")
add_dependencies(test_reliability mdp)
gtest_discover_tests(test_reliability DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
