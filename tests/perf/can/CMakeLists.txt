# Per-cycle cost of the CAN backends (see can_driver_bench.cpp).
skillsynth_add_benchmark(can_driver_bench SOURCES can_driver_bench.cpp
  LIBS skillsynth_can_sim)
