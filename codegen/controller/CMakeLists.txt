# The cascaded controller: its design (gains + constants from the spec) and
# the double-precision reference implementation.
add_library(upright_controller
  src/controller_design.cpp
  src/reference_controller.cpp
  src/design_file.cpp)
target_include_directories(upright_controller PUBLIC include)
target_link_libraries(upright_controller PUBLIC upright_spec PRIVATE yaml-cpp fmt::fmt)
