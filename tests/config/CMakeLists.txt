# Malformed problem files (cases/*.yaml, written by make_cases.py): each must be rejected by
# `mdp validate` with the position and message in its header. One CTest test per file.
file(GLOB CONFIG_CASES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/cases CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cases/*.yaml)
list(SORT CONFIG_CASES)
string(JOIN "," CONFIG_CASE_LIST ${CONFIG_CASES})
add_executable(test_config_cases test_config_cases.cpp)
target_link_libraries(test_config_cases PRIVATE mdp_plugins_all GTest::gtest_main)
target_compile_definitions(test_config_cases PRIVATE MDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MDP_BINARY="$<TARGET_FILE:mdp>"
  MDP_CONFIG_CASES="${CONFIG_CASE_LIST}")
add_dependencies(test_config_cases mdp)
gtest_discover_tests(test_config_cases DISCOVERY_TIMEOUT 60)
