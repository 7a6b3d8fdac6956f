add_executable(bench_tune bench_tune.cpp)
target_compile_definitions(bench_tune PRIVATE UPRIGHT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
target_link_libraries(bench_tune PRIVATE upright_references upright_tuner upright_verify upright_spec upright_cli11
  fmt::fmt)
