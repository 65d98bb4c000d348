# shoal_oscillators: the paper's maps, devices, networks, clocks and analysis (Sec. II).
add_library(shoal_oscillators
  bifurcation.cc
  calibration.cc
  clock.cc
  clocked_network.cc
  dac.cc
  delayed.cc
  device.cc
  lyapunov.cc
  map.cc
  mirror_detector.cc
  network.cc
  period.cc
  random_gains.cc
  ratio.cc
  second_iterate.cc
  stationary.cc
  status.cc
  sweep.cc
  sync.cc
)
target_include_directories(shoal_oscillators PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shoal_oscillators PUBLIC shoal_common Eigen3::Eigen OpenMP::OpenMP_CXX)
