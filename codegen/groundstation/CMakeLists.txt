# Ground-station code: an MSP client over a serial port (a robot's HC-05,
# or the PIL board's pty), the blackbox download and decoding behind
# `upright blackbox`, and the live monitor behind `upright monitor`. The MSP
# framing is the board's (upright/pil_board.hpp: msp_request,
# MspReplyDecoder), not the firmware's parser; the blackbox's layout
# constants and CRC, the MSP messages' layouts and the fault codes are the firmware's own headers (the
# format has one source), their decoding is written here. The monitor's page
# is a mustache template of its own (templates/ is the generator's) drawn
# with the report's SVG plots.
add_library(upright_groundstation
  src/msp_client.cpp
  src/flash_readback.cpp
  src/blackbox_record.cpp
  src/blackbox_download.cpp
  src/fault_names.cpp
  src/monitor.cpp
  ${PROJECT_SOURCE_DIR}/firmware/storage/crc16.cpp
  ${PROJECT_SOURCE_DIR}/firmware/protocol/msp_messages.cpp)
target_include_directories(upright_groundstation PUBLIC include PRIVATE ${PROJECT_SOURCE_DIR}/firmware)
target_link_libraries(upright_groundstation PUBLIC upright_spec upright_board upright_controller
  PUBLIC upright_avr_build PRIVATE upright_report upright_mustache fmt::fmt)
target_compile_definitions(upright_groundstation PRIVATE
  UPRIGHT_MONITOR_TEMPLATE="${CMAKE_CURRENT_SOURCE_DIR}/templates/monitor.html.mustache"
  UPRIGHT_TOOL_VERSION="${PROJECT_VERSION}")
