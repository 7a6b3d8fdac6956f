set(models_dir UPRIGHT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
upright_gtest(tuner_tests LABEL unit SOURCES test_loop_model.cpp test_tuner.cpp test_live_tuning_band.cpp
  LIBRARIES upright_tuner upright_plant upright_fixedpoint DEFINITIONS ${models_dir} UPRIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The loop model against MIL, and the committed DC design on the nonlinear plant.
upright_gtest(tuner_closed_loop_tests LABEL closed_loop SOURCES test_loop_vs_mil.cpp
  LIBRARIES upright_tuner upright_verify upright_spec
  DEFINITIONS ${models_dir} UPRIGHT_GENERATED_DIR="${PROJECT_SOURCE_DIR}/generated")

# The achievable-values analysis and the retunes after a plant check (a few tunes: closed_loop).
upright_gtest(tuner_achievable_tests LABEL closed_loop TIMEOUT 300 SOURCES test_achievable.cpp test_plant_check.cpp
  LIBRARIES upright_tuner upright_spec DEFINITIONS ${models_dir})
