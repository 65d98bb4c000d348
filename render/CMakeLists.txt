# shoal_render: off-screen OpenGL (OSMesa, GL 4.5 core) field maps and plots written as PNG.
# OSMesa, libpng and FreeType stay behind render's own headers (GlContext, png_io, FontAtlas).
add_library(shoal_render
  animation.cc
  bifurcation_plot.cc
  canvas.cc
  color_range.cc
  color_scale.cc
  colormap.cc
  field_map.cc
  field_map_layout.cc
  font_atlas.cc
  image.cc
  line_plot.cc
  marching_squares.cc
  plot_common.cc
  png_io.cc
  quantity.cc
  renderer.cc
  scalar_field.cc
  scene.cc
  scene_view.cc
  slice_scene.cc
  sweep_plot.cc
  ticks.cc
  time_series_plot.cc
  internal/axes.cc
  internal/colorbar.cc
  internal/gpu_state.cc
  internal/map_overlay.cc
  internal/mesh.cc
  internal/osmesa_context.cc
  internal/viridis_table.cc
)
target_include_directories(shoal_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shoal_render
  PUBLIC shoal_common
  PRIVATE OSMesa::OSMesa PNG::PNG Freetype::Freetype)
