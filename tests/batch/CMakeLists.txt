# Tests of `shoal batch` (tools/batch/). The batch sources are compiled into the test programs
# (the shoal executable is not a library).
set(SHOAL_BATCH_SOURCES
  ${PROJECT_SOURCE_DIR}/tools/batch/sweep_value.cc
  ${PROJECT_SOURCE_DIR}/tools/batch/toml_path.cc
  ${PROJECT_SOURCE_DIR}/tools/batch/sweep_spec.cc
  ${PROJECT_SOURCE_DIR}/tools/batch/sweep_expand.cc
  ${PROJECT_SOURCE_DIR}/tools/batch/hash.cc
  ${PROJECT_SOURCE_DIR}/tools/batch/run_record.cc
  ${PROJECT_SOURCE_DIR}/tools/batch/manifest.cc
  ${PROJECT_SOURCE_DIR}/tools/batch/shard.cc
  ${PROJECT_SOURCE_DIR}/tools/batch/child_process.cc
  ${PROJECT_SOURCE_DIR}/tools/batch/run_pool.cc
  ${PROJECT_SOURCE_DIR}/tools/batch/interrupt.cc
  ${PROJECT_SOURCE_DIR}/tools/batch/progress.cc
  ${PROJECT_SOURCE_DIR}/tools/batch/results_table.cc
  ${PROJECT_SOURCE_DIR}/tools/batch/batch_plan.cc
  ${PROJECT_SOURCE_DIR}/tools/batch/scheduler_local.cc
  ${PROJECT_SOURCE_DIR}/tools/batch/merge.cc
  ${PROJECT_SOURCE_DIR}/tools/batch/sweep_curve.cc
)
set(SHOAL_BATCH_LIBS shoal_common tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt)

shoal_add_test(shoal_batch_tests
  SOURCES toml_path_test.cc sweep_spec_test.cc sweep_expand_test.cc results_table_test.cc
          shard_test.cc run_pool_test.cc batch_plan_test.cc sweep_curve_test.cc
          ${SHOAL_BATCH_SOURCES}
  LIBS ${SHOAL_BATCH_LIBS})

# Shipped sweep files plan, and their point scenes pass the engine's loader.
shoal_add_test(shoal_shipped_sweeps_tests
  SOURCES shipped_sweeps_test.cc ${SHOAL_BATCH_SOURCES}
  LIBS ${SHOAL_BATCH_LIBS} shoal_scene)

# The interrupt flag is process-wide: its test has a program of its own.
shoal_add_test(shoal_batch_interrupt_tests
  SOURCES interrupt_test.cc ${SHOAL_BATCH_SOURCES}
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
