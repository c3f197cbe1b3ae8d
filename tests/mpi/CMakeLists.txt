# mpirun with 1, 2 and 3 ranks gives the same sweep outputs, byte for byte, as a run without it.
# A shell test: exit 77 (skipped) where mpirun is missing or cannot start, or under sanitizers.
if(MDP_WITH_MPI)
  add_test(NAME mpi.sweep_ranks
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_ranks.sh $<TARGET_FILE:mdp> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/out "${MPIEXEC_EXECUTABLE}")
  set_tests_properties(mpi.sweep_ranks PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# The learner tuning's trials over 1, 2 and 3 ranks: the same tuned file as without mpirun.
if(MDP_WITH_MPI)
  add_test(NAME mpi.tune_ranks
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tune_ranks.sh $<TARGET_FILE:mdp> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/tune-out "${MPIEXEC_EXECUTABLE}")
  set_tests_properties(mpi.tune_ranks PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# compare's pool over 1, 2 and 3 ranks: the same results.json apart from timing, each task run once.
if(MDP_WITH_MPI)
  add_test(NAME mpi.compare_ranks
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compare_ranks.sh $<TARGET_FILE:mdp> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/compare-out "${MPIEXEC_EXECUTABLE}")
  set_tests_properties(mpi.compare_ranks PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS mpi)
endif()
