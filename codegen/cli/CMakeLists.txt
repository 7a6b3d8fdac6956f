add_executable(upright
  main.cpp
  cmd_check.cpp)
target_compile_definitions(upright PRIVATE UPRIGHT_VERSION="${PROJECT_VERSION}")
target_link_libraries(upright PRIVATE upright_spec upright_cli11 fmt::fmt)
set_target_properties(upright PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
