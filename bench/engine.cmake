# Engine benchmark: the paper's Part 3 triangle with one device moving, 10 s simulated.
shoal_add_bench(engine_bench SOURCES engine_bench.cc LIBS shoal_engine)
