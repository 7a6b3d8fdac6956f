# CMake toolchain file for the AVR firmware (avr-gcc 5.4 from Debian's gcc-avr,
# avr-libc, binutils-avr).
#
#   cmake -S <firmware project> -B <dir> -DCMAKE_TOOLCHAIN_FILE=cmake/avr-toolchain.cmake \
#         [-DAVR_MCU=atmega328p] [-DAVR_F_CPU=16000000]
#
# Sets the compilers, the target flags (-mmcu, F_CPU, no exceptions, no RTTI:
# avr-gcc has no libstdc++), and AVR_OBJCOPY / AVR_SIZE / AVR_OBJDUMP for HEX
# files and size reports. Executables get the .elf suffix.

set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR avr)

set(AVR_MCU atmega328p CACHE STRING "AVR part for -mmcu")
set(AVR_F_CPU 16000000 CACHE STRING "CPU clock in Hz (F_CPU)")
# try_compile projects re-read this file; hand them the same part and clock.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES AVR_MCU AVR_F_CPU)

find_program(AVR_GCC avr-gcc)
find_program(AVR_GXX avr-g++)
find_program(AVR_OBJCOPY avr-objcopy)
find_program(AVR_SIZE avr-size)
find_program(AVR_OBJDUMP avr-objdump)
foreach(tool AVR_GCC AVR_GXX AVR_OBJCOPY AVR_SIZE)
  if(NOT ${tool})
    message(FATAL_ERROR "avr-toolchain: ${tool} not found; install gcc-avr, binutils-avr and avr-libc")
  endif()
endforeach()

set(CMAKE_C_COMPILER ${AVR_GCC})
set(CMAKE_CXX_COMPILER ${AVR_GXX})
set(CMAKE_ASM_COMPILER ${AVR_GCC})
set(CMAKE_OBJCOPY ${AVR_OBJCOPY} CACHE FILEPATH "objcopy for HEX files")
set(CMAKE_SIZE ${AVR_SIZE} CACHE FILEPATH "size for budget reports")

set(_avr_target_flags "-mmcu=${AVR_MCU} -DF_CPU=${AVR_F_CPU}UL")
set(CMAKE_C_FLAGS_INIT "${_avr_target_flags} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT
    "${_avr_target_flags} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics")
set(CMAKE_ASM_FLAGS_INIT "${_avr_target_flags}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-mmcu=${AVR_MCU} -Wl,--gc-sections")
# Size, not speed: -O2 gains nothing over -Os on this part (REFERENCES.md).
# Cache entries rather than *_INIT values: CMake appends its own -O3 to the
# latter, and the last -O wins.
set(CMAKE_C_FLAGS_RELEASE "-Os -DNDEBUG" CACHE STRING "")
set(CMAKE_CXX_FLAGS_RELEASE "-Os -DNDEBUG" CACHE STRING "")
set(CMAKE_C_FLAGS_MINSIZEREL "-Os -DNDEBUG" CACHE STRING "")
set(CMAKE_CXX_FLAGS_MINSIZEREL "-Os -DNDEBUG" CACHE STRING "")
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-Os -g -DNDEBUG" CACHE STRING "")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-Os -g -DNDEBUG" CACHE STRING "")
set(CMAKE_C_FLAGS_DEBUG "-Og -g" CACHE STRING "")
set(CMAKE_CXX_FLAGS_DEBUG "-Og -g" CACHE STRING "")

set(CMAKE_EXECUTABLE_SUFFIX_C .elf)
set(CMAKE_EXECUTABLE_SUFFIX_CXX .elf)

# Nothing from the host: headers and libraries come from avr-libc only.
set(CMAKE_FIND_ROOT_PATH /usr/lib/avr)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
# There is no host to run a test executable on; check the compilers with a library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
