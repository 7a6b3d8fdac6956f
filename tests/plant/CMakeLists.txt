# Plant tests: the multibody model, the motor laws, the linearisation, LQR runs.
set(models_dir UPRIGHT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
upright_gtest(test_plant_unit LABEL unit
  SOURCES test_actuator_laws.cpp test_energy.cpp test_linearize.cpp test_stepper_bench.cpp test_imu_kinematics.cpp
  LIBRARIES upright_plant upright_spec DEFINITIONS ${models_dir})
upright_gtest(test_plant_closed_loop LABEL closed_loop SOURCES test_closed_loop.cpp test_floor_contact.cpp
  LIBRARIES upright_plant upright_spec DEFINITIONS ${models_dir})

add_test(NAME plant.cli_simulate_lqr_csv
  COMMAND ${CMAKE_COMMAND} -DUPRIGHT=$<TARGET_FILE:upright> -DSPEC=${PROJECT_SOURCE_DIR}/models/seed-robot.yaml
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_simulate.cmake)
set_tests_properties(plant.cli_simulate_lqr_csv PROPERTIES LABELS closed_loop)
