# The reference controllers: the peer conversion's factors and the LQR design
# on the linear model (unit); the LQR sweep on the nonlinear plant (closed_loop).
set(models_dir UPRIGHT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
upright_gtest(references_unit_tests LABEL unit SOURCES test_peer_defaults.cpp test_lqr_design.cpp
  LIBRARIES upright_references upright_spec DEFINITIONS ${models_dir})
upright_gtest(references_closed_loop_tests LABEL closed_loop SOURCES test_lqr_sweep.cpp
  LIBRARIES upright_references upright_spec DEFINITIONS ${models_dir})
