# MIL runner plumbing and physics (closed_loop), SIL closed loop against MIL (sil).
set(source_dir UPRIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
upright_gtest(verify_mil_tests LABEL closed_loop SOURCES test_mil.cpp test_step_pulses.cpp
  LIBRARIES upright_verify upright_spec DEFINITIONS ${source_dir})
upright_gtest(verify_sil_tests LABEL sil SOURCES test_sil_closed_loop.cpp
  LIBRARIES upright_verify upright_spec DEFINITIONS ${source_dir})

# The plant check of a tuned design (MIL at every corner, then SIL).
upright_gtest(verify_plant_measurement_tests LABEL sil TIMEOUT 300 SOURCES test_plant_measurement.cpp
  LIBRARIES upright_verify upright_spec DEFINITIONS ${source_dir})

# `upright tune` on the seed robot: plant check, design byte for byte.
upright_gtest(verify_tune_command_tests LABEL closed_loop TIMEOUT 300 SOURCES test_tune_command.cpp
  LIBRARIES upright_spec DEFINITIONS ${source_dir} UPRIGHT_TEST_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch"
  UPRIGHT_BINARY="$<TARGET_FILE:upright>")
add_dependencies(verify_tune_command_tests upright)
