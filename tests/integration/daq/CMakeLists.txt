# The DAQ driver's comedilib path against the kernel's comedi_test, run inside
# the RT VM through the rtvm hook (toolchain/rtvm/README.md); on the host it
# skips itself (no /dev/comedi0).
skillsynth_add_gtest(daq_comedi_test LABEL integration THREADS
  SOURCES daq_comedi_test.cpp
  LIBS skillsynth_daq_comedi skillsynth_daq_fake PkgConfig::COMEDI)
set_property(GLOBAL APPEND PROPERTY SKILLSYNTH_RTVM_TESTS daq_comedi_test)

# skillsynth-rt --hal daq as a process (refusals before any cycle).
skillsynth_add_gtest(daq_cli_test LABEL integration THREADS
  SOURCES daq_cli_test.cpp
  LIBS)
add_dependencies(daq_cli_test skillsynth-rt)
