# Rendering benchmarks: field maps per second (with and without PNG encoding), plots.
# bench/report_render.sh <build dir> prints them as a Markdown section.
shoal_add_bench(render_bench SOURCES render_bench.cc LIBS shoal_render)
