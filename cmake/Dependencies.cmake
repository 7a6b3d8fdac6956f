# Finds every host dependency; a missing one stops configure with the name of
# the Debian package that provides it (scripts/setup.sh installs them all).

function(upright_missing what package)
  message(FATAL_ERROR
    "upright: ${what} not found. Install the Debian package '${package}' "
    "(scripts/setup.sh installs every dependency).")
endfunction()

find_package(Eigen3 3.4 QUIET NO_MODULE)
if(NOT TARGET Eigen3::Eigen)
  upright_missing("Eigen 3.4" libeigen3-dev)
endif()

find_package(Simbody 3.7 QUIET)
if(NOT Simbody_FOUND)
  upright_missing("Simbody 3.7" libsimbody-dev)
endif()
# Debian's Simbody is built without NDEBUG and its State layout differs under
# NDEBUG, so every translation unit that includes Simbody must see it undefined.
add_library(upright_simbody INTERFACE)
target_link_libraries(upright_simbody INTERFACE SimTKsimbody SimTKmath SimTKcommon)
target_compile_options(upright_simbody INTERFACE -UNDEBUG -Wno-deprecated-declarations)

find_package(PkgConfig QUIET)
if(NOT PKG_CONFIG_FOUND)
  upright_missing("pkg-config" pkg-config)
endif()
pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt>=3.11)
if(NOT IPOPT_FOUND)
  upright_missing("Ipopt 3.11 (pkg-config 'ipopt')" coinor-libipopt-dev)
endif()

find_package(yaml-cpp 0.7 QUIET)
if(NOT yaml-cpp_FOUND)
  upright_missing("yaml-cpp" libyaml-cpp-dev)
endif()

find_package(fmt 9 QUIET)
if(NOT fmt_FOUND)
  upright_missing("fmt" libfmt-dev)
endif()

find_package(GTest 1.12 QUIET)
if(NOT GTest_FOUND)
  upright_missing("GoogleTest" libgtest-dev)
endif()

# The tuner evaluates its robustness corners and random starts, and verify its
# runs, on every core
# (OpenMP: GCC's own, libgomp, comes with g++).
find_package(OpenMP QUIET COMPONENTS CXX)
if(NOT OpenMP_CXX_FOUND)
  upright_missing("OpenMP for C++ (libgomp)" libgomp1)
endif()

find_package(OpenSSL QUIET COMPONENTS Crypto)
if(NOT OpenSSL_FOUND)
  upright_missing("OpenSSL libcrypto (SHA-256 of specs and generated files)" libssl-dev)
endif()

find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp)
if(NOT CLI11_INCLUDE_DIR)
  upright_missing("CLI11" libcli11-dev)
endif()
add_library(upright_cli11 INTERFACE)
target_include_directories(upright_cli11 SYSTEM INTERFACE ${CLI11_INCLUDE_DIR})

find_path(MUSTACHE_INCLUDE_DIR kainjow/mustache.hpp)
if(NOT MUSTACHE_INCLUDE_DIR)
  upright_missing("kainjow mustache" libkainjow-mustache-dev)
endif()
add_library(upright_mustache INTERFACE)
target_include_directories(upright_mustache SYSTEM INTERFACE ${MUSTACHE_INCLUDE_DIR})

find_path(SIMAVR_INCLUDE_DIR simavr/sim_avr.h)
find_library(SIMAVR_LIBRARY simavr)
find_library(SIMAVR_PARTS_LIBRARY simavrparts)
if(NOT SIMAVR_INCLUDE_DIR OR NOT SIMAVR_LIBRARY)
  upright_missing("libsimavr" libsimavr-dev)
endif()
find_library(ELF_LIBRARY elf)
if(NOT ELF_LIBRARY)
  upright_missing("libelf" libelf-dev)
endif()
add_library(upright_simavr INTERFACE)
target_include_directories(upright_simavr SYSTEM INTERFACE ${SIMAVR_INCLUDE_DIR} ${SIMAVR_INCLUDE_DIR}/simavr)
target_link_libraries(upright_simavr INTERFACE ${SIMAVR_LIBRARY} ${ELF_LIBRARY})

# The AVR side is built by the `upright build` command through
# cmake/avr-toolchain.cmake; here we only check that the tools exist.
foreach(tool_pkg IN ITEMS "avr-gcc;gcc-avr" "avr-g++;gcc-avr" "avr-objcopy;binutils-avr"
                          "avr-size;binutils-avr" "avrdude;avrdude" "simavr;simavr")
  list(GET tool_pkg 0 tool)
  list(GET tool_pkg 1 pkg)
  string(MAKE_C_IDENTIFIER "${tool}" var)
  find_program(UPRIGHT_${var}_PROGRAM ${tool})
  if(NOT UPRIGHT_${var}_PROGRAM)
    upright_missing("${tool}" ${pkg})
  endif()
endforeach()
if(NOT EXISTS /usr/lib/avr/include/avr/io.h)
  upright_missing("avr-libc headers" avr-libc)
endif()
set(UPRIGHT_BOOTLOADER_HEX /usr/share/arduino/hardware/arduino/avr/bootloaders/atmega/ATmegaBOOT_168_atmega328.hex)
if(NOT EXISTS ${UPRIGHT_BOOTLOADER_HEX})
  upright_missing("Arduino bootloaders (ATmegaBOOT_168_atmega328.hex)" arduino-core-avr)
endif()
