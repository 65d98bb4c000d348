# Oscillator benchmarks (bench/oscillators_bench.cc): map updates, network steps (per-dipole
# O(m) and full matrix O(m^2), m = 10 .. 1e4), a 2000 x 2000 bifurcation diagram and the
# fig:Coll sweep. bench/report_oscillators.sh <build dir> runs them next to the numpy baselines
# in bench/baselines/ and prints a Markdown section.
shoal_add_bench(oscillators_bench SOURCES oscillators_bench.cc LIBS shoal_oscillators)
