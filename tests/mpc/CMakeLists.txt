file(GLOB MPC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM MPC_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_allocation.cpp)
add_executable(test_mpc ${MPC_TEST_SOURCES})
target_link_libraries(test_mpc PRIVATE mdp_plugins_all GTest::gtest_main)
# The DP tests' tiny integrator (tests/dp/tiny_problem.hpp) is shared, not copied.
target_include_directories(test_mpc PRIVATE ${PROJECT_SOURCE_DIR}/tests/dp)
target_compile_definitions(test_mpc PRIVATE MDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_mpc DISCOVERY_TIMEOUT 60)

# Its own program: it replaces the global operator new to count allocations.
add_executable(test_mpc_allocation test_allocation.cpp)
target_link_libraries(test_mpc_allocation PRIVATE mdp_plugins_all GTest::gtest_main)
target_include_directories(test_mpc_allocation PRIVATE ${PROJECT_SOURCE_DIR}/tests/dp)
target_compile_definitions(test_mpc_allocation PRIVATE MDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_mpc_allocation DISCOVERY_TIMEOUT 60)
