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
