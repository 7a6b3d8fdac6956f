add_executable(bench_plant bench_plant.cpp)
target_compile_definitions(bench_plant PRIVATE UPRIGHT_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../models")
target_link_libraries(bench_plant PRIVATE upright_plant upright_spec)
