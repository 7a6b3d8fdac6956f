# The fault matrix: PIL cases with their asserted outcomes, shared by the
# fault tests (label fault) and `upright all`'s report.
add_library(upright_faults
  src/fault_runner.cpp
  src/fault_matrix.cpp
  src/pil_outcome.cpp)
target_include_directories(upright_faults PUBLIC include PRIVATE src)
target_link_libraries(upright_faults PUBLIC upright_board upright_spec PRIVATE fmt::fmt)
