add_executable(sensors_tests
  test_normal_source.cpp
  test_mpu6050_measurement.cpp
  test_mpu6050_dlpf.cpp
  test_mpu6050_registers.cpp
  test_mpu6050_faults.cpp)
target_link_libraries(sensors_tests PRIVATE upright_sensors upright_spec GTest::gtest_main)
target_compile_definitions(sensors_tests PRIVATE UPRIGHT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
gtest_discover_tests(sensors_tests PROPERTIES LABELS unit)
