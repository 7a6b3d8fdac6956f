# What each AVR project of the firmware sets up first (this folder's
# CMakeLists.txt and the compile check in tests/firmware/avr/): the AVR
# toolchain, a Release build unless told otherwise, avr-gcc 5.4's newest
# dialect, and the register-free logic's sources.
if(NOT CMAKE_SYSTEM_PROCESSOR STREQUAL "avr")
  message(FATAL_ERROR "configure this project with -DCMAKE_TOOLCHAIN_FILE=cmake/avr-toolchain.cmake")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

include(${CMAKE_CURRENT_LIST_DIR}/logic_sources.cmake)

set(CMAKE_CXX_STANDARD 14)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS ON)   # -std=gnu++14, avr-gcc 5.4's newest dialect
