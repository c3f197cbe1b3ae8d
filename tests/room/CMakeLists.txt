# The walkthrough's problem (docs/new-problem.md, examples/room/fan-coil.yaml): its `mdp compare --quick`
# end to end, as a new user runs it. Release trees only (the sanitizer, TSan and fuzz trees leave it out;
# label `compare`).
if(MDP_SANITIZE OR MDP_TSAN OR MDP_FUZZ)
  return()
endif()
add_executable(test_room test_room.cpp)
target_include_directories(test_room PRIVATE ${PROJECT_SOURCE_DIR}/tests/app)
target_link_libraries(test_room PRIVATE GTest::gtest_main fmt::fmt nlohmann_json::nlohmann_json)
add_dependencies(test_room mdp)
target_compile_definitions(test_room PRIVATE MDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MDP_BINARY="$<TARGET_FILE:mdp>")
gtest_discover_tests(test_room DISCOVERY_TIMEOUT 60 PROPERTIES LABELS compare TIMEOUT 600)
