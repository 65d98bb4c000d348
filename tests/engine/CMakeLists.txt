# Tests of engine/. Add further test sources to the SOURCES list.
shoal_add_test(shoal_engine_tests
  SOURCES
    hydrodynamics_test.cc
    body_world_test.cc
    scene_bodies_test.cc
    motion_script_test.cc
    event_queue_test.cc
    hardware_chain_test.cc
    coupling_test.cc
    self_calibration_test.cc
    simulation_test.cc
    stepping_test.cc
  LIBS shoal_engine OpenMP::OpenMP_CXX)

# Scene files: loader, writer, validation, shipped scenes (no Bullet world needed).
shoal_add_test(shoal_scene_tests
  SOURCES
    scene_loader_test.cc
    scene_validation_test.cc
    shipped_scenes_test.cc
  LIBS shoal_scene)

# Every shipped scene, run for a few steps through the coupled engine.
shoal_add_test(shoal_shipped_scene_run_tests
  SOURCES shipped_scenes_run_test.cc
  LIBS shoal_engine)
