# Tests of field/. Two binaries so each stays under a minute in Release: the fast unit and
# behaviour tests, and the accuracy tests against exact solutions (convergence studies).
# List sources by name (the PFMG engineer adds their files to SHOAL_FIELD_TEST_SOURCES).
set(SHOAL_FIELD_TEST_SOURCES
  lattice_green_test.cc
  grid_test.cc
  shape_test.cc
  conductivity_map_test.cc
  cholmod_solver_test.cc
  cholmod_weak_cell_test.cc
  pfmg_solver_test.cc
  multigrid_solver_test.cc
  multigrid_robustness_test.cc
  solver_strategy_test.cc
  bar_resistor_test.cc
  reciprocity_test.cc
  smooth_motion_test.cc
  moving_box_test.cc
  bad_geometry_test.cc
  vti_writer_test.cc
  self_resistance_2d_test.cc
  transfer_readings_test.cc
  prediction_test.cc
  tank_green_test.cc
  internal/neumann_box_green_test.cc
  internal/neumann_box_green.cc
)
shoal_add_test(shoal_field_tests SOURCES ${SHOAL_FIELD_TEST_SOURCES}
  LIBS shoal_field OpenMP::OpenMP_CXX)

set(SHOAL_FIELD_ACCURACY_TEST_SOURCES
  point_source_test.cc
  tank_exact_test.cc
  sphere_test.cc
  tank_calibration_test.cc
  split_accuracy_test.cc
  internal/neumann_box_green.cc
  internal/sphere_reference.cc
)
shoal_add_test(shoal_field_accuracy_tests SOURCES ${SHOAL_FIELD_ACCURACY_TEST_SOURCES}
  LIBS shoal_field)
