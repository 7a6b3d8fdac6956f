upright_gtest(controller_tests LABEL unit SOURCES test_reference_controller.cpp test_design_file.cpp
  LIBRARIES upright_controller DEFINITIONS UPRIGHT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
