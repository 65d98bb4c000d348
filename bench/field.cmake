# Field benchmarks (bench/field_bench.cc) and the PFMG tolerance study
# (bench/field_tolerance.cc, which writes the table of docs/solver-tolerance.md).
# bench/report_field.sh runs both and prints the field section of docs/performance.md.
shoal_add_bench(field_bench SOURCES field_bench.cc LIBS shoal_field)
shoal_add_bench(field_tolerance SOURCES field_tolerance.cc LIBS shoal_field)
# Scratch tuning of PFMG settings (bench/pfmg_tuning_bench.cc).
shoal_add_bench(pfmg_tuning_bench SOURCES pfmg_tuning_bench.cc LIBS shoal_field)
# The study behind the MultigridOptions defaults (bench/multigrid_tuning_bench.cc).
shoal_add_bench(multigrid_tuning_bench SOURCES multigrid_tuning_bench.cc LIBS shoal_field)
