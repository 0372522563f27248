# `prepare` on a 10 s, 16-joint recording at 30 Hz with N = 60 (issue 5: under 2 ms).
skillsynth_add_benchmark(bench_traj_prepare SOURCES prepare_bench.cpp LIBS skillsynth_host_traj)
