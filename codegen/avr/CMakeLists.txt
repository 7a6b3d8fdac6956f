# What `upright build` needs on the host: the firmware config header
# renderer (spec -> register values -> templates/firmware_config.hpp.mustache),
# the budget analysis of the AVR ELF (sections, static stack depth), and the
# build of firmware/ itself with its toolchain file and the host cmake; the
# firmware's identity and its readback over MSP after a flash (the MSP
# framing is the PIL board's, upright/pil_board.hpp).
add_library(upright_avr_build
  src/firmware_config.cpp
  src/avr_budget.cpp
  src/firmware_build.cpp
  src/verification_stamp.cpp
  src/firmware_identity.cpp)
target_include_directories(upright_avr_build PUBLIC include)
# The blackbox's sizing (firmware/storage/blackbox.hpp, header-only constants) for the build's report.
target_include_directories(upright_avr_build PRIVATE ${PROJECT_SOURCE_DIR}/firmware)
target_link_libraries(upright_avr_build PUBLIC upright_spec PRIVATE upright_fixedpoint upright_mustache upright_board fmt::fmt)
target_compile_definitions(upright_avr_build PRIVATE UPRIGHT_FIRMWARE_DIR="${PROJECT_SOURCE_DIR}/firmware"
  UPRIGHT_AVR_TOOLCHAIN="${PROJECT_SOURCE_DIR}/cmake/avr-toolchain.cmake" UPRIGHT_CMAKE_COMMAND="${CMAKE_COMMAND}")
