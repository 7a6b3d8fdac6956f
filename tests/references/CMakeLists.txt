# The reference controllers: the peer conversion's factors and the LQR design
# on the linear model (unit); the LQR sweep on the nonlinear plant (closed_loop).
add_executable(references_unit_tests test_peer_defaults.cpp test_lqr_design.cpp)
target_link_libraries(references_unit_tests PRIVATE upright_references upright_spec GTest::gtest_main)
target_compile_definitions(references_unit_tests PRIVATE UPRIGHT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
gtest_discover_tests(references_unit_tests PROPERTIES LABELS unit)

add_executable(references_closed_loop_tests test_lqr_sweep.cpp)
target_link_libraries(references_closed_loop_tests PRIVATE upright_references upright_spec GTest::gtest_main)
target_compile_definitions(references_closed_loop_tests PRIVATE UPRIGHT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
gtest_discover_tests(references_closed_loop_tests PROPERTIES LABELS closed_loop)
