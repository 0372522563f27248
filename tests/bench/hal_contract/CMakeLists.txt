# One typed contract suite over every HAL backend (mock, CiA 402 and packed
# hand on the virtual CAN bus, the DAQ driver on fake Comedi boards).
skillsynth_add_gtest(hal_contract_test LABEL bench THREADS
  SOURCES hal_contract_test.cpp
  LIBS skillsynth_can_sim skillsynth_daq_fake skillsynth_hal_mock)
