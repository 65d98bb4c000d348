# Tests of the `shoal` subcommands orbit / bifurcation / plot / paper / render and of the paper-claims
# table.
# The tools sources are compiled in directly (the shoal executable cannot be linked into a test).
shoal_add_test(shoal_tools_tests
  SOURCES
    paper_claims_test.cc
    cmd_orbit_bifurcation_test.cc
    cmd_plot_test.cc
    cmd_render_test.cc
    command_harness.cc
    ${PROJECT_SOURCE_DIR}/tools/cmd_render.cc
    ${PROJECT_SOURCE_DIR}/tools/render_bridge.cc
    ${PROJECT_SOURCE_DIR}/tools/cmd_orbit.cc
    ${PROJECT_SOURCE_DIR}/tools/cmd_bifurcation.cc
    ${PROJECT_SOURCE_DIR}/tools/cmd_plot.cc
    ${PROJECT_SOURCE_DIR}/tools/cmd_paper.cc
    ${PROJECT_SOURCE_DIR}/tools/paper_analysis.cc
    ${PROJECT_SOURCE_DIR}/tools/paper_claims.cc
    ${PROJECT_SOURCE_DIR}/tools/paper_claims_maps.cc
    ${PROJECT_SOURCE_DIR}/tools/paper_claims_coupled.cc
    ${PROJECT_SOURCE_DIR}/tools/paper_claims_collective.cc
    ${PROJECT_SOURCE_DIR}/tools/paper_claims_delayed.cc
    ${PROJECT_SOURCE_DIR}/tools/paper_network_options.cc
  LIBS shoal_engine shoal_field shoal_render shoal_oscillators shoal_common CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
       OpenMP::OpenMP_CXX)
