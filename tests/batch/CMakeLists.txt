# Tests of `shoal batch` (tools/batch/), linking the shoal_tools library.
set(SHOAL_BATCH_LIBS shoal_tools)

shoal_add_test(shoal_batch_tests
  SOURCES toml_path_test.cc sweep_spec_test.cc sweep_expand_test.cc results_table_test.cc
          shard_test.cc run_pool_test.cc batch_plan_test.cc sweep_curve_test.cc
  LIBS ${SHOAL_BATCH_LIBS})

# Shipped sweep files plan, and their point scenes pass the engine's loader.
shoal_add_test(shoal_shipped_sweeps_tests
  SOURCES shipped_sweeps_test.cc
  LIBS ${SHOAL_BATCH_LIBS})

# The interrupt flag is process-wide: its test has a program of its own.
shoal_add_test(shoal_batch_interrupt_tests
  SOURCES interrupt_test.cc
  LIBS ${SHOAL_BATCH_LIBS})

# End to end with the real `shoal run`: one process at 1 and 2 jobs, two shards + merge, and
# mpirun -np 2 must give byte-identical results.csv; a killed batch resumes to the same table.
if(EXISTS "${PROJECT_SOURCE_DIR}/tools/cmd_run.cc")
  add_test(NAME batch_end_to_end
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/end_to_end.sh $<TARGET_FILE:shoal>
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/small_sweep.toml ${CMAKE_CURRENT_BINARY_DIR}/e2e)
  set_tests_properties(batch_end_to_end PROPERTIES LABELS "mpi" TIMEOUT 600
                       ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE;OMP_NUM_THREADS=1;OPENBLAS_NUM_THREADS=1")
else()
  message(STATUS "batch: end-to-end test batch_end_to_end not added: tools/cmd_run.cc "
                 "(`shoal run`) does not exist yet")
endif()
