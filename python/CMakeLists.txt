# The Python package libmdp: a pybind11 extension (libmdp_ext) and the pure-Python Gymnasium layer,
# assembled in ${CMAKE_BINARY_DIR}/python/libmdp so that PYTHONPATH=build/python makes `import libmdp` work.
set(MDP_PY_DIR ${CMAKE_BINARY_DIR}/python/libmdp)
# Gymnasium 1.0.0 and Stable-Baselines3 2.4.1 (not Debian packages) sit beside the project, unmodified.
# The tests use them only when the interpreter cannot import them (-DMDP_THIRD_PARTY_PYTHON=/none: never).
get_filename_component(MDP_THIRD_PARTY_PYTHON_DEFAULT ${PROJECT_SOURCE_DIR}/../shared/third_party/python ABSOLUTE)
set(MDP_THIRD_PARTY_PYTHON ${MDP_THIRD_PARTY_PYTHON_DEFAULT} CACHE PATH "Gymnasium/SB3 for the tests, when not installed")

if(MDP_SANITIZE OR MDP_TSAN OR MDP_FUZZ)
  # An instrumented extension cannot load into Debian's uninstrumented interpreter.
  message(STATUS "MDP_PYTHON: off in sanitizer/TSan/fuzz trees (an instrumented extension cannot load into python3)")
  if(MDP_BUILD_TESTS)
    add_test(NAME python_skipped COMMAND sh -c "echo 'Python tests skipped: this tree is built with sanitizers, and \
an instrumented extension cannot load into the uninstrumented /usr/bin/python3'; exit 77")
    set_tests_properties(python_skipped PROPERTIES SKIP_RETURN_CODE 77 LABELS python)
  endif()
  return()
endif()
if(NOT MDP_PYTHON)
  return()
endif()

# Debian's interpreter: the one whose packages (numpy, pytest, torch) the tests use; another python3
# may come first on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the libmdp package")
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(WARNING "MDP_PYTHON: Python 3 development files or pybind11 not found (install python3-dev pybind11-dev "
                  "python3-pybind11, or configure with -DMDP_PYTHON=OFF); the Python package is not built")
  return()
endif()
message(STATUS "MDP_PYTHON: building the libmdp package for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}), "
               "pybind11 ${pybind11_VERSION}")

set(MDP_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
  CACHE STRING "Where cmake --install puts the libmdp package, relative to the prefix")

# NO_EXTRAS: no LTO (a serial link of minutes on two cores); visibility stays hidden.
# The report writers come from the runs library, which the `mdp` program links too.
pybind11_add_module(libmdp_ext MODULE NO_EXTRAS src/module.cpp src/batch.cpp src/pool.cpp src/py_controller.cpp
  src/obs_writer.cpp)
target_link_libraries(libmdp_ext PRIVATE mdp_plugins_all mdp_runs nlohmann_json::nlohmann_json mdp_warnings)
file(RELATIVE_PATH MDP_PY_RPATH ${CMAKE_INSTALL_PREFIX}/${MDP_PYTHON_INSTALL_DIR}/libmdp
  ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
# $ORIGIN first: the pip build (setup.py) puts the core library beside the extension.
set_target_properties(libmdp_ext PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${MDP_PY_DIR}
  INSTALL_RPATH "$ORIGIN;$ORIGIN/${MDP_PY_RPATH}")

# The pure-Python layer, copied (configure_file re-runs CMake when a source changes).
file(GLOB MDP_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/libmdp/*.py)
foreach(f ${MDP_PY_SOURCES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${MDP_PY_DIR}/${name} COPYONLY)
endforeach()
# Where the registered ids find their problem files in the build tree (installed: libmdp/problems).
file(WRITE ${MDP_PY_DIR}/_build_paths.py
  "# Written by CMake: the build tree's problem files.\nPROBLEMS_DIR = r'${PROJECT_SOURCE_DIR}/examples'\n")

install(TARGETS libmdp_ext LIBRARY DESTINATION ${MDP_PYTHON_INSTALL_DIR}/libmdp COMPONENT python_ext)
# For setup.py only (`cmake --install --component python_ext`): the core library beside the extension.
install(TARGETS mdp_core LIBRARY DESTINATION ${MDP_PYTHON_INSTALL_DIR}/libmdp COMPONENT python_ext EXCLUDE_FROM_ALL)
install(FILES ${MDP_PY_SOURCES} DESTINATION ${MDP_PYTHON_INSTALL_DIR}/libmdp)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/cabin ${PROJECT_SOURCE_DIR}/examples/mountaincar
  DESTINATION ${MDP_PYTHON_INSTALL_DIR}/libmdp/problems)
# The drive cycles examples/cabin/ev.yaml reads as ../../data/drive-cycles (from problems/cabin).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/drive-cycles DESTINATION ${MDP_PYTHON_INSTALL_DIR}/libmdp/data)

if(MDP_BUILD_TESTS)
  # The tests need Gymnasium, Stable-Baselines3 and torch (not hard dependencies of the package): from
  # the interpreter itself, else from the shared folder beside the project; without them they are
  # skipped, saying what to install (MDP_REQUIRE_PYTHON=1 at test time makes that a failure: .ci/run).
  set(MDP_PY_PATH ${CMAKE_BINARY_DIR}/python)
  set(MDP_PY_PROBE "import importlib.util as u; print(' '.join(m for m in ('gymnasium', 'stable_baselines3', 'torch', 'optuna') if u.find_spec(m) is None))")
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "${MDP_PY_PROBE}" OUTPUT_VARIABLE MDP_PY_MISSING
    OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(MDP_PY_MISSING AND EXISTS ${MDP_THIRD_PARTY_PYTHON})
    execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${MDP_THIRD_PARTY_PYTHON} ${Python3_EXECUTABLE} -c
      "${MDP_PY_PROBE}" OUTPUT_VARIABLE MDP_PY_MISSING_SHARED OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT MDP_PY_MISSING_SHARED STREQUAL MDP_PY_MISSING)
      set(MDP_PY_PATH "${MDP_PY_PATH}:${MDP_THIRD_PARTY_PYTHON}")
      set(MDP_PY_MISSING "${MDP_PY_MISSING_SHARED}")
      message(STATUS "MDP_PYTHON: tests take Gymnasium and Stable-Baselines3 from ${MDP_THIRD_PARTY_PYTHON}")
    endif()
  endif()
  # Optuna is needed by the tuner's smoke test only.
  string(REPLACE "optuna" "" MDP_PY_MISSING_CORE "${MDP_PY_MISSING}")
  string(STRIP "${MDP_PY_MISSING_CORE}" MDP_PY_MISSING_CORE)
  set(MDP_PY_SKIP_NOTE ${CMAKE_BINARY_DIR}/python_tests_skipped.txt)
  file(REMOVE ${MDP_PY_SKIP_NOTE})
  # A skipped test prints its line (and `make test` repeats it after CTest's summary).
  function(mdp_python_skipped name line)
    file(APPEND ${MDP_PY_SKIP_NOTE} "${line}\n")
    message(STATUS "MDP_PYTHON: ${line}")
    add_test(NAME ${name} COMMAND sh -c "echo '${line}'; \
if [ \"$MDP_REQUIRE_PYTHON\" = 1 ]; then echo 'MDP_REQUIRE_PYTHON=1: the Python tests must run'; exit 1; fi; exit 77")
    set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 LABELS python)
  endfunction()
  set(MDP_PY_TESTS env vector evaluate checker errors pickle registration sb3 observation install tune no_packages)
  if(MDP_PY_MISSING_CORE)
    mdp_python_skipped(python_skipped "Python tests skipped: ${Python3_EXECUTABLE} cannot import \
${MDP_PY_MISSING_CORE}; install them (pip install gymnasium==1.0.0 stable-baselines3==2.4.1; apt install \
python3-torch) or put them on PYTHONPATH")
    set(MDP_PY_TESTS)
  elseif(MDP_PY_MISSING MATCHES "optuna")
    mdp_python_skipped(python_tune "python_tune skipped: ${Python3_EXECUTABLE} cannot import optuna; install it \
(apt install python3-optuna, or make deps)")
    list(REMOVE_ITEM MDP_PY_TESTS tune)
  endif()
  foreach(t ${MDP_PY_TESTS})
    add_test(NAME python_${t} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
      ${PROJECT_SOURCE_DIR}/tests/python/test_${t}.py)
    set(env "PYTHONPATH=${MDP_PY_PATH}" "MDP_BUILD_DIR=${CMAKE_BINARY_DIR}" "MDP_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      "OMP_NUM_THREADS=1")
    set_tests_properties(python_${t} PROPERTIES LABELS python TIMEOUT 900 ENVIRONMENT "${env}")
  endforeach()
endif()
