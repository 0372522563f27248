# DDS setpoint-path latency against a running skillsynth-rt: a measurement
# tool, not a Google Benchmark (it needs the controller as a second process).
# scripts/setpoint-latency runs it beside ddsperf ping/pong.
add_executable(setpoint_latency setpoint_latency.cpp)
target_link_libraries(setpoint_latency PRIVATE skillsynth_host_dds)
skillsynth_target(setpoint_latency)
