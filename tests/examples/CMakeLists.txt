# Every example works after the README's build, as a new user would run it (the `mdp` binary).
add_executable(test_examples test_examples.cpp test_calibration.cpp)
target_include_directories(test_examples PRIVATE ${PROJECT_SOURCE_DIR}/tests/app)
target_link_libraries(test_examples PRIVATE GTest::gtest_main fmt::fmt nlohmann_json::nlohmann_json)
add_dependencies(test_examples mdp)
foreach(plugin mdp_fan_noise mdp_hill_climb)
  if(TARGET ${plugin})
    add_dependencies(test_examples ${plugin})
  endif()
endforeach()
target_compile_definitions(test_examples PRIVATE MDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MDP_BINARY="$<TARGET_FILE:mdp>"
  MDP_FAN_NOISE="$<$<TARGET_EXISTS:mdp_fan_noise>:$<TARGET_FILE:mdp_fan_noise>>"
  MDP_HILL_CLIMB="$<$<TARGET_EXISTS:mdp_hill_climb>:$<TARGET_FILE:mdp_hill_climb>>")
gtest_discover_tests(test_examples DISCOVERY_TIMEOUT 60 PROPERTIES LABELS threaded TIMEOUT 900)
