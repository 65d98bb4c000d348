# shoal_tools: every subcommand of the `shoal` program and the batch runner, as a library the
# program and the tests link. Each subcommand is one cmd_<name>.cc that registers itself at
# static initialisation (command_registry.h); list new sources here by name. Programs that
# need the commands registered link it whole (shoal_link_tools below), so that the linker
# keeps registrations nothing references.
add_library(shoal_tools STATIC
  command_registry.cc
  scene_args.cc
  render_bridge.cc
  cmd_batch.cc
  batch/sweep_value.cc batch/toml_path.cc batch/sweep_spec.cc batch/sweep_expand.cc
  batch/hash.cc batch/run_record.cc batch/manifest.cc batch/shard.cc batch/child_process.cc
  batch/run_pool.cc batch/interrupt.cc batch/progress.cc batch/results_table.cc
  batch/batch_plan.cc batch/scheduler_local.cc batch/scheduler_mpi.cc batch/merge.cc
  batch/sweep_curve.cc
  cmd_check.cc
  cmd_orbit.cc
  cmd_run.cc
  cmd_render.cc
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
target_include_directories(shoal_tools PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shoal_tools PUBLIC shoal_common shoal_oscillators shoal_field shoal_engine
                      shoal_render CLI11::CLI11 fmt::fmt MPI::MPI_CXX tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)

# Links shoal_tools whole into `target` (the self-registered commands must not be dropped).
function(shoal_link_tools target)
  target_link_libraries(${target} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,shoal_tools>")
endfunction()

add_executable(shoal main.cc)
shoal_link_tools(shoal)
