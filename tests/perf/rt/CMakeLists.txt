# Benchmarks of the RT cycle (see rt_loop_bench.cpp for what each measures).
skillsynth_add_benchmark(rt_loop_bench SOURCES rt_loop_bench.cpp
  LIBS skillsynth_rt_loop skillsynth_hal_mock)
