# The `shoal` program. Each subcommand is one tools/cmd_<name>.cc that registers itself;
# list it here by name.
add_executable(shoal
  main.cc
  cmd_batch.cc batch/sweep_value.cc batch/toml_path.cc batch/sweep_spec.cc batch/sweep_expand.cc batch/hash.cc batch/run_record.cc batch/manifest.cc batch/shard.cc batch/child_process.cc batch/run_pool.cc batch/interrupt.cc batch/progress.cc batch/results_table.cc batch/batch_plan.cc batch/scheduler_local.cc batch/scheduler_mpi.cc batch/merge.cc batch/sweep_curve.cc
  cmd_orbit.cc
  cmd_run.cc
  cmd_render.cc
  render_bridge.cc
  cmd_bifurcation.cc
  cmd_plot.cc
  cmd_paper.cc
  paper_analysis.cc
  paper_claims.cc
  paper_claims_maps.cc
  paper_claims_coupled.cc
  paper_claims_collective.cc
  paper_claims_delayed.cc
  paper_network_options.cc
)
target_include_directories(shoal PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(shoal PRIVATE shoal_common CLI11::CLI11 fmt::fmt)
target_link_libraries(shoal PRIVATE MPI::MPI_CXX tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
foreach(lib shoal_oscillators shoal_field shoal_engine shoal_render)
  if(TARGET ${lib})
    target_link_libraries(shoal PRIVATE ${lib})
  endif()
endforeach()
