# What `upright build` needs on the host: the firmware config header
# renderer (spec -> register values -> templates/firmware_config.hpp.mustache)
# and the budget analysis of the AVR ELF (sections, static stack depth).
add_library(upright_avr_build
  src/firmware_config.cpp
  src/avr_budget.cpp)
target_include_directories(upright_avr_build PUBLIC include)
target_link_libraries(upright_avr_build PUBLIC upright_spec PRIVATE upright_fixedpoint upright_mustache fmt::fmt)
