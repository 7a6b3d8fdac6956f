add_library(upright_spec
  src/spec_loader.cpp
  src/yaml_reader.cpp
  src/spec_summary.cpp
  src/sha256.cpp
  src/file_io.cpp
  src/run_command.cpp
  src/spec_edit.cpp
  src/scenarios.cpp)
target_include_directories(upright_spec PUBLIC include)
target_link_libraries(upright_spec PUBLIC fmt::fmt yaml-cpp PRIVATE OpenSSL::Crypto)
target_compile_options(upright_spec PRIVATE -Wno-dangling-pointer)
