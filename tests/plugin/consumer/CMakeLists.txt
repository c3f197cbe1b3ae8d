# A program built against the installed package that uses every bundled module through
# libmdp::plugins (tests/plugin configures, builds and runs it).
cmake_minimum_required(VERSION 3.25)
project(mdp_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(libmdp REQUIRED)
add_executable(mdp_consumer main.cpp)
target_link_libraries(mdp_consumer PRIVATE libmdp::plugins)
