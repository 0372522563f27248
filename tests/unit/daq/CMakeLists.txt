# drivers/daq: conversions against comedilib, the layout loader, start-up
# checks, instruction lists and the driver on fake boards (all in-process,
# about 2 s in total).
if(SKILLSYNTH_WITH_COMEDI)
  skillsynth_add_gtest(daq_test LABEL unit THREADS
    SOURCES physical_range_test.cpp daq_config_test.cpp board_check_test.cpp cycle_program_test.cpp daq_hardware_test.cpp
    LIBS skillsynth_daq_fake PkgConfig::COMEDI)
endif()

# The cycle allocates nothing (interposed allocator; not under sanitizers,
# which interpose malloc themselves).
if(NOT SKILLSYNTH_SANITIZE)
  skillsynth_add_gtest(daq_zero_alloc_test LABEL unit THREADS
    SOURCES daq_zero_alloc_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
    LIBS skillsynth_daq_fake)
  target_include_directories(daq_zero_alloc_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
endif()
