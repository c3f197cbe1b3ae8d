# report.html (issue 30), end to end: one --quick compare of the paper cabin and one of Mountain Car
# (ctest fixtures, shared by the checks), a small sweep, a tuning and a calibration (mdp fit); each page's structure and its
# byte-for-byte rebuild by `mdp report`, then headless Chromium on the pages (report_pages.py; skipped
# with one line naming the Debian packages where they are missing, required by .ci/run).
# Release trees only: the sanitizer, TSan and fuzz trees leave these out.
if(MDP_SANITIZE OR MDP_TSAN OR MDP_FUZZ)
  return()
endif()
if(EXISTS /usr/bin/python3)
  set(py /usr/bin/python3)  # (Debian's python3-selenium is for the system interpreter)
else()
  find_package(Python3 COMPONENTS Interpreter)
  if(NOT Python3_Interpreter_FOUND)
    return()
  endif()
  set(py ${Python3_EXECUTABLE})
endif()
set(script ${CMAKE_CURRENT_SOURCE_DIR}/report_pages.py)
set(w ${CMAKE_CURRENT_BINARY_DIR})
set(src ${PROJECT_SOURCE_DIR}/examples)

function(report_fixture name out)
  add_test(NAME report.${name}_run COMMAND ${py} ${script} run $<TARGET_FILE:mdp> ${w}/${out} -- ${ARGN})
  set_tests_properties(report.${name}_run PROPERTIES FIXTURES_SETUP report_${name} SKIP_RETURN_CODE 77 TIMEOUT 300
                                                     LABELS report)
endfunction()
report_fixture(cabin cabin compare ${src}/cabin/paper.yaml --quick --seeds 1 --threads 2 --no-alpha --tune-evals 6
               --set solver.episodes=600 --set scenarios.test.count=20 --set scenarios.train.count=10)
report_fixture(mc mc compare ${src}/mountaincar/mountaincar.yaml --quick --seeds 1 --threads 2 --no-alpha
               --set solver.episodes=100 --set scenarios.test.count=5)
report_fixture(sweep sweep sweep ${src}/mountaincar/mountaincar.yaml --grid solver.lambda=0.8,0.9 --grid solver.alpha=0.05,0.1
               --set solver.episodes=30 --set scenarios.test.count=3 --threads 2)
report_fixture(tune tune.yaml tune ${src}/cabin/paper.yaml --controller bang-bang-avg --max-evals 4 --train-scenarios 3 --no-test
               --quiet)
report_fixture(fit fit/cabin.yaml fit ${src}/calibration/cabin.yaml --logs ${src}/calibration/warmup.csv
               --validate ${src}/calibration/cooldown.csv --max-evals 400 --starts 2 --bootstrap 4 --threads 2 --quiet)
report_fixture(tune_solver tune-solver.yaml tune ${src}/cabin/paper.yaml --solver sarsa-lambda --first-rung 3 --rungs 2
               --episodes 60 --train-scenarios 3 --quiet)

foreach(name cabin mc fit)
  add_test(NAME report.${name}_static COMMAND ${py} ${script} static $<TARGET_FILE:mdp> ${w}/${name})
  set_tests_properties(report.${name}_static PROPERTIES FIXTURES_REQUIRED report_${name} SKIP_RETURN_CODE 77
                                                        LABELS report)
endforeach()
add_test(NAME report.cabin_browser COMMAND ${py} ${script} browser ${w}/cabin)
set_tests_properties(report.cabin_browser PROPERTIES FIXTURES_REQUIRED report_cabin SKIP_RETURN_CODE 77 TIMEOUT 120
                                                     LABELS report)
add_test(NAME report.mc_browser COMMAND ${py} ${script} browser ${w}/mc ${w}/sweep/report.html ${w}/tune.html
                                         ${w}/tune-solver.html ${w}/fit)
set_tests_properties(report.mc_browser PROPERTIES FIXTURES_REQUIRED
                                                  "report_mc;report_sweep;report_tune;report_tune_solver;report_fit"
                                                  SKIP_RETURN_CODE 77 TIMEOUT 120 LABELS report)
