# shoal_field: the quasi-static conduction problem (grid, conductivity map, electrodes,
# linear solvers, transfer resistances, VTK output). List sources by name.
set(SHOAL_FIELD_SOURCES
  grid.cc
  linear_solver.cc
  shape.cc
  electrode.cc
  conductivity_map.cc
  cholmod_solver.cc
  pfmg_solver.cc
  multigrid_solver.cc
  solver_strategy.cc
  field_solver.cc
  vti_writer.cc
  vti_reader.cc
  box_green.cc
  lattice_box_green.cc
  tank_calibration.cc
  internal/lattice_green.cc
  internal/face_system_check.cc
  internal/newly_active_guess.cc
)
add_library(shoal_field ${SHOAL_FIELD_SOURCES})
target_include_directories(shoal_field PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shoal_field
  PUBLIC shoal_common Eigen3::Eigen
  PRIVATE SuiteSparse::CHOLMOD OpenMP::OpenMP_CXX fmt::fmt
  PRIVATE HYPRE::HYPRE MPI::MPI_CXX)
