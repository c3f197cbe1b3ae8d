add_library(mdp_controllers register.cpp)
target_include_directories(mdp_controllers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(mdp_controllers PUBLIC mdp_core)
