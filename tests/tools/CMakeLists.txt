# Tests of the `shoal` subcommands (run, check, orbit, bifurcation, plot, paper, render) and of
# the paper-claims table, driving the commands in-process through the shoal_tools library.
shoal_add_test(shoal_tools_tests
  SOURCES
    paper_claims_test.cc
    cmd_orbit_bifurcation_test.cc
    cmd_plot_test.cc
    cmd_render_test.cc
    cmd_run_test.cc
    command_harness.cc
    ${PROJECT_SOURCE_DIR}/tests/field/internal/neumann_box_green.cc
  LIBS OpenMP::OpenMP_CXX)
shoal_link_tools(shoal_tools_tests)

# `shoal run` as a child process, interrupted by SIGINT / SIGTERM at many moments.
shoal_add_test(shoal_signal_tests SOURCES signal_test.cc)
target_compile_definitions(shoal_signal_tests PRIVATE SHOAL_BINARY="$<TARGET_FILE:shoal>")
add_dependencies(shoal_signal_tests shoal)
