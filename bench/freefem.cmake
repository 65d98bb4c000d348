# Static tank against FreeFEM (bench/report_freefem.sh; docs/freefem-baseline.md): shoal's side
# of the comparison. The exact reference is field's test helper (Neumann Green's function of
# the box), compiled in read-only.
shoal_add_bench(field_static_tank
  SOURCES field_static_tank.cc ${PROJECT_SOURCE_DIR}/tests/field/internal/neumann_box_green.cc
  LIBS shoal_field)
