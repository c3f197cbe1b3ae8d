# Each module is its own library with one registration function; mdp_plugins_all links them.
add_library(mdp_classic classic/mountain_car.cpp)
target_include_directories(mdp_classic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mdp_classic PUBLIC mdp_core)

add_library(mdp_plugins_all all.cpp)
target_include_directories(mdp_plugins_all PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mdp_plugins_all PUBLIC mdp_core mdp_classic)
