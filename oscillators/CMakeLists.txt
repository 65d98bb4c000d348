# shoal_oscillators: the paper's maps, devices, networks, clocks and analysis (Sec. II).
add_library(shoal_oscillators
  bifurcation.cc
  calibration.cc
  clock.cc
  clocked_network.cc
  dac.cc
  delayed.cc
  internal/lane_kernel_avx2.cc
  internal/lane_kernel_baseline.cc
  device.cc
  lyapunov.cc
  map.cc
  mirror_detector.cc
  network.cc
  perception/beat_analyzer.cc
  perception/change_detector.cc
  perception/coupling_estimator.cc
  perception/device_perception.cc
  perception/impedance_monitor.cc
  perception/internal/fft.cc
  perception/neighbour_count.cc
  perception/period_two_tracker.cc
  perception/ratio_estimator.cc
  perception/receiver_replica.cc
  perception/self_path.cc
  perception/sync_orbit.cc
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
# The bifurcation kernel is also built for AVX2 (without FMA, so it rounds exactly like the
# baseline build) and chosen at run time with __builtin_cpu_supports.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(internal/lane_kernel_avx2.cc PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma")
  set_source_files_properties(internal/lane_kernel_baseline.cc PROPERTIES
    COMPILE_DEFINITIONS SHOAL_OSC_HAVE_AVX2_KERNEL)
endif()
