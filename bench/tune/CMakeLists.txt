add_executable(bench_tune bench_tune.cpp)
target_compile_definitions(bench_tune PRIVATE UPRIGHT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
target_link_libraries(bench_tune PRIVATE upright_references upright_tuner upright_verify upright_spec upright_cli11
  fmt::fmt)

# The linear loop model against MIL, signal by signal, for one design.
add_executable(loop_vs_mil loop_vs_mil.cpp)
target_link_libraries(loop_vs_mil PRIVATE upright_tuner upright_verify upright_spec upright_cli11 fmt::fmt)
