# shoal_engine: Bullet world, hydrodynamics, motion scripts, events, hardware chain and the
# coupled simulation loop. Sources are listed by name; append new files to the list below.
set(SHOAL_ENGINE_SOURCES
  hydrodynamics.cc
  motion_script.cc
  body_world.cc
  event_queue.cc
  hardware_chain.cc
  scene_bodies.cc
  coupling.cc
  self_calibration.cc
  device_params.cc
  model.cc
  device_runtime.cc
  field_coupling.cc
  event_timeline.cc
  recorder.cc
  step.cc
  simulation.cc
  run_options.cc
  run_result.cc
  run_output.cc
  run_summary.cc
  saved_snapshot.cc
)
add_library(shoal_engine ${SHOAL_ENGINE_SOURCES})
target_include_directories(shoal_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(shoal_engine SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_link_libraries(shoal_engine
  PUBLIC shoal_common Eigen3::Eigen
  PRIVATE ${BULLET_LIBRARIES} tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
          OpenMP::OpenMP_CXX)
target_link_libraries(shoal_engine PUBLIC shoal_oscillators shoal_field)

# Scene files: data model, TOML loader and writer, validation (owned by "scenes"). A library of
# its own so that tools and tests can read scenes without the Bullet world; shoal_engine links it.
add_library(shoal_scene
  scene_spec.cc
  scene_loader.cc
  scene_writer.cc
  scene_validation.cc
  scene_overrides.cc
  internal/toml_reader.cc
  internal/convex_geometry.cc
)
target_include_directories(shoal_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shoal_scene
  PUBLIC shoal_common Eigen3::Eigen
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt)
target_link_libraries(shoal_engine PUBLIC shoal_scene)
