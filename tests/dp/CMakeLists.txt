file(GLOB DP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_dp ${DP_TEST_SOURCES})
target_link_libraries(test_dp PRIVATE mdp_plugins_all GTest::gtest_main)
# The tests also reach the module's internal headers (layout, slice solver, policy data).
target_include_directories(test_dp PRIVATE ${PROJECT_SOURCE_DIR}/plugins/dp)
target_compile_definitions(test_dp PRIVATE MDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_dp DISCOVERY_TIMEOUT 60 PROPERTIES LABELS threaded)
