# Tests of shoal_render. The GL tests decode the PNGs with libpng and check pixels; the
# golden image lives in tests/render/golden/ (regenerate: see docs/rendering.md).
shoal_add_test(shoal_render_tests
  SOURCES
    animation_test.cc
    color_range_test.cc
    color_scale_test.cc
    colormap_test.cc
    field_map_test.cc
    marching_squares_test.cc
    plots_test.cc
    png_io_test.cc
    scalar_field_test.cc
    scene_view_test.cc
    slice_scene_test.cc
    text_test.cc
    ticks_test.cc
    test_support.cc
  LIBS shoal_render)

# The example pictures of docs/rendering.md (not a test): shoal_render_examples docs/img
add_executable(shoal_render_examples make_examples.cc)
target_include_directories(shoal_render_examples PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(shoal_render_examples PRIVATE shoal_render)
