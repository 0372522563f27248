# libFuzzer targets, one per parser of outside input (README.md here). Each is
# one skillsynth_fuzz_target() call (cmake/SkillsynthFuzz.cmake); its seeds are
# in corpus/<name>/.

skillsynth_fuzz_target(robot_yaml robot_yaml_fuzz.cpp LIBS skillsynth_hal)
skillsynth_fuzz_target(recording_csv recording_csv_fuzz.cpp LIBS skillsynth_host_common)
skillsynth_fuzz_target(calibration_csv calibration_csv_fuzz.cpp LIBS skillsynth_host_calib)
skillsynth_fuzz_target(calibration_yaml calibration_yaml_fuzz.cpp LIBS skillsynth_host_calib)

# The wire conversion is private to rt/comms (its src/wire.hpp).
get_target_property(_comms_dir skillsynth_rt_comms SOURCE_DIR)
# An input is a session of many samples and cycles: allow long ones.
skillsynth_fuzz_target(dds_sample dds_sample_fuzz.cpp INCLUDES ${_comms_dir}/src ARGS -max_len=16384
                       LIBS skillsynth_rt_comms skillsynth_rt_core skillsynth_proto)

# drivers/can frame decoders (can_fuzz_frame.hpp: flags, id, len, payload).
skillsynth_fuzz_target(can_tpdo can_tpdo_fuzz.cpp LIBS skillsynth_can)
skillsynth_fuzz_target(can_emcy can_emcy_fuzz.cpp LIBS skillsynth_can)
skillsynth_fuzz_target(can_heartbeat can_heartbeat_fuzz.cpp LIBS skillsynth_can)
skillsynth_fuzz_target(can_sdo can_sdo_fuzz.cpp LIBS skillsynth_can)
skillsynth_fuzz_target(can_packed can_packed_fuzz.cpp LIBS skillsynth_can)
