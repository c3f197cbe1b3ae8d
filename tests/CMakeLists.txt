# Every folder under tests/ with a CMakeLists.txt is a test module (fuzz is built separately).
# Every test target gets the project's warnings.
link_libraries(mdp_warnings)
file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT children)
foreach(child ${children})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt
     AND NOT child STREQUAL "fuzz")
    add_subdirectory(${child})
  endif()
endforeach()
