# Ground-station code: an MSP client over a serial port (a robot's HC-05,
# or the PIL board's pty) and the blackbox download and decoding behind
# `upright blackbox`. The MSP framing is the board's (upright/pil_board.hpp:
# msp_request, MspReplyDecoder), not the firmware's parser; the blackbox's
# layout constants and CRC are the firmware's own headers (the format has
# one source), its decoding is written here.
add_library(upright_groundstation
  src/msp_client.cpp
  src/blackbox_record.cpp
  src/blackbox_download.cpp
  ${PROJECT_SOURCE_DIR}/firmware/storage/crc16.cpp)
target_include_directories(upright_groundstation PUBLIC include PRIVATE ${PROJECT_SOURCE_DIR}/firmware)
target_link_libraries(upright_groundstation PUBLIC upright_spec upright_board PRIVATE upright_avr_build fmt::fmt)
