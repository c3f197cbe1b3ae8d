add_library(mdp_cabin register.cpp)
target_include_directories(mdp_cabin PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(mdp_cabin PUBLIC mdp_core)
