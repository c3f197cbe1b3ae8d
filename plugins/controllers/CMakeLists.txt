add_library(mdp_controllers register.cpp hvac_io.cpp laws.cpp fuzzy.cpp fuzzy_engine.cpp)
target_include_directories(mdp_controllers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mdp_controllers PUBLIC mdp_core PRIVATE PkgConfig::FUZZYLITE)
