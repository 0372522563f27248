# One read+write cycle of the DAQ driver on the fake backend (see daq_cycle_bench.cpp).
skillsynth_add_benchmark(daq_cycle_bench SOURCES daq_cycle_bench.cpp LIBS skillsynth_daq_fake)
