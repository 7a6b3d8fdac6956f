# Sensor models: the MPU6050 as the firmware sees it (register file, I2C,
# DLPF, sampling, noise, faults).
add_library(upright_sensors
  src/mpu6050.cpp
  src/mpu6050_design.cpp
  src/normal_source.cpp)
target_include_directories(upright_sensors PUBLIC include)
target_link_libraries(upright_sensors PUBLIC upright_spec)
