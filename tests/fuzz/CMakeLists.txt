# libFuzzer targets (clang only; `make fuzz` configures a separate tree with MDP_FUZZ=ON, which
# instruments every library with -fsanitize=fuzzer-no-link,address,undefined).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MDP_FUZZ needs clang++ (libFuzzer): configure with CXX=clang++")
endif()
add_executable(fuzz_problem fuzz_problem.cpp)
target_link_libraries(fuzz_problem PRIVATE mdp_plugins_all)
target_compile_definitions(fuzz_problem PRIVATE MDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(fuzz_problem PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_problem PRIVATE -fsanitize=fuzzer)
