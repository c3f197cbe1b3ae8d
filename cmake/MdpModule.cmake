# mdp_add_module(NAME <target> EXPORT_NAME <name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# One convention for every module: headers in <folder>/include/mdp/<module>/, a static library
# (position-independent, so plugin libraries can link it), alias libmdp::<name>, installed and
# exported with the package, the project's warnings as a private usage requirement.
function(mdp_add_module)
  cmake_parse_arguments(M "" "NAME;EXPORT_NAME" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${M_NAME} ${M_SOURCES})
  add_library(libmdp::${M_EXPORT_NAME} ALIAS ${M_NAME})
  set_target_properties(${M_NAME} PROPERTIES EXPORT_NAME ${M_EXPORT_NAME} POSITION_INDEPENDENT_CODE ON)
  target_compile_features(${M_NAME} PUBLIC cxx_std_20)
  target_include_directories(${M_NAME} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${M_NAME} PUBLIC ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS} $<BUILD_INTERFACE:mdp_warnings>)
  install(TARGETS ${M_NAME} EXPORT libmdpTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endfunction()
