# Tests of engine/. Add further test sources to the SOURCES list.
shoal_add_test(shoal_engine_tests
  SOURCES
    hydrodynamics_test.cc
    body_world_test.cc
    motion_script_test.cc
    event_queue_test.cc
    hardware_chain_test.cc
  LIBS shoal_engine)

# Scene files: loader, writer, validation, shipped scenes (no Bullet world needed).
shoal_add_test(shoal_scene_tests
  SOURCES
    scene_loader_test.cc
    scene_validation_test.cc
    shipped_scenes_test.cc
  LIBS shoal_scene)
