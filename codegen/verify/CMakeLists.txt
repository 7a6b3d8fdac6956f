# Verification runners: MIL (nonlinear plant + MPU6050 model + reference
# controller), the requirements table, and the SIL closed loop (the generated
# code in the same loop), and the host side of the PIL bit-exact check.
add_library(upright_verify
  src/mil.cpp
  src/step_pulses.cpp
  src/verify.cpp
  src/sil_closed_loop.cpp
  src/pil_vectors.cpp
  src/pil_level.cpp
  src/plant_measurement.cpp
  src/controller_log.cpp)
target_include_directories(upright_verify PUBLIC include)
target_link_libraries(upright_verify PUBLIC upright_plant upright_sensors upright_controller upright_tuner
  upright_fixedpoint upright_board PRIVATE fmt::fmt OpenMP::OpenMP_CXX)
