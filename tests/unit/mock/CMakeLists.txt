skillsynth_add_gtest(mock_plant_test LABEL unit
  SOURCES
    plant_physics_test.cpp
    sensors_test.cpp
    faults_test.cpp
    hal_contract_test.cpp
    mock_hardware_test.cpp
    gifu_plant_test.cpp
    gaussian_noise_test.cpp
  LIBS skillsynth_hal_mock Threads::Threads)
