shoal_add_test(oscillators_test
  SOURCES
    bifurcation_test.cc
    calibration_test.cc
    clock_test.cc
    clocked_network_test.cc
    dac_test.cc
    delayed_test.cc
    lyapunov_test.cc
    map_test.cc
    mirror_detector_test.cc
    network_test.cc
    period_test.cc
    ratio_test.cc
    second_iterate_test.cc
    sync_test.cc
    validation_test.cc
  LIBS shoal_oscillators)

# The perception estimators (oscillators/perception/). The suites that need the receiver
# chain and the self-calibration link shoal_engine through the testbed
# (perception/testbed.h).
add_library(shoal_perception_testbed STATIC
  perception/current_bed.cc perception/scenario.cc perception/testbed.cc)
target_include_directories(shoal_perception_testbed PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shoal_perception_testbed PUBLIC shoal_engine shoal_oscillators)

shoal_add_test(oscillators_perception_test
  SOURCES
    perception/beat_analyzer_test.cc
    perception/change_detector_test.cc
    perception/coupling_estimator_test.cc
    perception/device_perception_test.cc
    perception/impedance_monitor_test.cc
    perception/neighbour_count_test.cc
    perception/period_two_tracker_test.cc
    perception/ratio_estimator_test.cc
    perception/receiver_replica_test.cc
    perception/self_path_test.cc
    perception/sync_orbit_test.cc
  LIBS shoal_perception_testbed)

# The accuracy study behind docs/perception.md (every table there comes from it).
add_executable(perception_study perception/perception_study.cc)
target_link_libraries(perception_study PRIVATE shoal_perception_testbed)
# Its reduced run is part of the suite (every section runs; a few seconds).
add_test(NAME PerceptionStudy.QuickRunCompletes COMMAND perception_study --quick)
set_tests_properties(PerceptionStudy.QuickRunCompletes PROPERTIES
  ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE;OMP_NUM_THREADS=2;OPENBLAS_NUM_THREADS=1" TIMEOUT 300)
