# PIL with the real firmware (labels pil and fault): `upright build` puts the
# seed robot's firmware under this binary folder, then the tests run that ELF
# on the PIL board. The build step reruns every time; the firmware's own
# cmake build is incremental.
set(_seed_build ${CMAKE_CURRENT_BINARY_DIR}/avr/seed-robot)
set(_seed_elf ${_seed_build}/cmake/upright_firmware.elf)
set(_seed_harness ${_seed_build}/cmake/upright_controller_harness.elf)
add_custom_target(upright_pil_seed_firmware
  COMMAND $<TARGET_FILE:upright> build ${PROJECT_SOURCE_DIR}/models/seed-robot.yaml --build-dir ${_seed_build}
  BYPRODUCTS ${_seed_elf} ${_seed_harness} ${_seed_build}/config/upright_firmware_config.hpp
  COMMENT "upright build: seed-robot firmware for the PIL tests"
  VERBATIM)
add_dependencies(upright_pil_seed_firmware upright)
set_property(GLOBAL PROPERTY upright_pil_seed_elf ${_seed_elf})

foreach(_suite firmware faults held_start drive equivalence live_tuning blackbox ground_station replay plant monitor wiring)
  add_executable(upright_pil_${_suite}_tests test_pil_${_suite}.cpp)
  add_dependencies(upright_pil_${_suite}_tests upright_pil_seed_firmware)
  target_link_libraries(upright_pil_${_suite}_tests PRIVATE upright_board upright_faults upright_spec GTest::gtest_main)
  target_compile_definitions(upright_pil_${_suite}_tests PRIVATE
    UPRIGHT_SEED_SPEC="${PROJECT_SOURCE_DIR}/models/seed-robot.yaml"
    UPRIGHT_SEED_FIRMWARE="${_seed_elf}"
    UPRIGHT_SEED_FIRMWARE_CONFIG="${_seed_build}/config/upright_firmware_config.hpp"
    UPRIGHT_SEED_HARNESS="${_seed_harness}"
    UPRIGHT_SEED_DESIGN="${PROJECT_SOURCE_DIR}/generated/seed-robot/design.yaml"
    UPRIGHT_SEED_GENERATED="${PROJECT_SOURCE_DIR}/generated/seed-robot")
endforeach()
# The held start and the drive against MIL, and the bit-exact check against the host build.
target_link_libraries(upright_pil_held_start_tests PRIVATE upright_verify)
target_link_libraries(upright_pil_drive_tests PRIVATE upright_verify)
target_link_libraries(upright_pil_equivalence_tests PRIVATE upright_verify)
target_link_libraries(upright_pil_live_tuning_tests PRIVATE upright_controller)
target_link_libraries(upright_pil_replay_tests PRIVATE upright_verify)
add_dependencies(upright_pil_replay_tests upright)
add_dependencies(upright_pil_plant_tests upright)
target_compile_definitions(upright_pil_plant_tests PRIVATE UPRIGHT_EXE="$<TARGET_FILE:upright>"
                           UPRIGHT_DC_SPEC="${PROJECT_SOURCE_DIR}/models/dc-encoder-robot.yaml")
gtest_discover_tests(upright_pil_plant_tests PROPERTIES LABELS "pil" TIMEOUT 300)
target_compile_definitions(upright_pil_replay_tests PRIVATE UPRIGHT_EXE="$<TARGET_FILE:upright>")
gtest_discover_tests(upright_pil_replay_tests PROPERTIES LABELS "pil" TIMEOUT 120)
target_link_libraries(upright_pil_ground_station_tests PRIVATE upright_controller)
gtest_discover_tests(upright_pil_firmware_tests PROPERTIES LABELS "pil" TIMEOUT 120)
gtest_discover_tests(upright_pil_held_start_tests PROPERTIES LABELS "pil" TIMEOUT 120)
gtest_discover_tests(upright_pil_drive_tests PROPERTIES LABELS "pil;closed_loop" TIMEOUT 120)
gtest_discover_tests(upright_pil_equivalence_tests PROPERTIES LABELS "pil" TIMEOUT 120)
gtest_discover_tests(upright_pil_live_tuning_tests PROPERTIES LABELS "pil" TIMEOUT 120)
# The ground station on the pty; its last test runs `upright pil --pty` on the seed's build folder.
add_dependencies(upright_pil_ground_station_tests upright)
target_compile_definitions(upright_pil_ground_station_tests PRIVATE
  UPRIGHT_EXE="$<TARGET_FILE:upright>"
  UPRIGHT_SEED_BUILD_DIR="${_seed_build}"
  UPRIGHT_TOOL_VERSION="${PROJECT_VERSION}"
  UPRIGHT_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/ground-station")
gtest_discover_tests(upright_pil_ground_station_tests PROPERTIES LABELS "pil" TIMEOUT 120)
# `upright monitor`'s library on the pty of a board paced at real time (about 6 s of wall time).
# Run alone: a board that must keep real time and answer within a poll
# period cannot share the two cores with a PIL test running flat out.
target_link_libraries(upright_pil_monitor_tests PRIVATE upright_groundstation)
add_dependencies(upright_pil_monitor_tests upright upright_pil_dc_firmware)
target_compile_definitions(upright_pil_monitor_tests PRIVATE UPRIGHT_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/monitor"
  UPRIGHT_EXE="$<TARGET_FILE:upright>"
  UPRIGHT_DC_SPEC="${PROJECT_SOURCE_DIR}/models/dc-encoder-robot.yaml"
  UPRIGHT_DC_FIRMWARE="${CMAKE_CURRENT_BINARY_DIR}/avr/dc-encoder-robot/cmake/upright_firmware.elf")
gtest_discover_tests(upright_pil_monitor_tests PROPERTIES LABELS "pil" TIMEOUT 60 RUN_SERIAL TRUE)
gtest_discover_tests(upright_pil_faults_tests PROPERTIES LABELS "fault" TIMEOUT 120)
# The blackbox after two fault cases and a power cycle, downloaded in-process
# and through a pty by `upright blackbox` (labels pil and fault).
# The DC robot's firmware is the interrupt-cycle tests' (below).
target_link_libraries(upright_pil_blackbox_tests PRIVATE upright_groundstation upright_avr_build)
add_dependencies(upright_pil_blackbox_tests upright upright_pil_dc_firmware)
target_compile_definitions(upright_pil_blackbox_tests PRIVATE UPRIGHT_EXE="$<TARGET_FILE:upright>"
                           UPRIGHT_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/blackbox"
                           UPRIGHT_DC_SPEC="${PROJECT_SOURCE_DIR}/models/dc-encoder-robot.yaml"
                           UPRIGHT_DC_FIRMWARE="${CMAKE_CURRENT_BINARY_DIR}/avr/dc-encoder-robot/cmake/upright_firmware.elf"
                           UPRIGHT_DC_FIRMWARE_CONFIG="${CMAKE_CURRENT_BINARY_DIR}/avr/dc-encoder-robot/config/upright_firmware_config.hpp")
# gtest_discover_tests (CMake 3.25) flattens a list in PROPERTIES ("pil;fault"
# becomes the label pil and a property named fault), so the two labels are
# set by a script ctest includes after the discovered list.
gtest_discover_tests(upright_pil_blackbox_tests TEST_LIST _blackbox_tests PROPERTIES TIMEOUT 300)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/blackbox_labels.cmake
     "set_tests_properties(\${_blackbox_tests} PROPERTIES LABELS \"pil;fault\")\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/blackbox_labels.cmake)

# The fault matrix on a robot that arms a second later than the seed: the DC
# robot at a 125 Hz control rate (its 256 calibration samples then take
# 2.05 s, past the battery monitor's 1 s verdict) with the link at 38,400 baud
# (at 115200 baud two periods' bytes would overflow the firmware's receive ring). Its spec
# is written here from the committed one, its controller generated from the
# DC robot's committed design (the gains are continuous-time), its firmware
# built like the seed's.
set(_slow_spec ${CMAKE_CURRENT_BINARY_DIR}/slow-arming/dc-encoder-robot-125hz.yaml)
set(_slow_generated ${CMAKE_CURRENT_BINARY_DIR}/slow-arming/generated)
set(_slow_build ${CMAKE_CURRENT_BINARY_DIR}/slow-arming/avr)
set(_slow_elf ${_slow_build}/cmake/upright_firmware.elf)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/models/dc-encoder-robot.yaml)
file(READ ${PROJECT_SOURCE_DIR}/models/dc-encoder-robot.yaml _slow_text)
foreach(_change "name: dc-encoder-robot|name: dc-encoder-robot-125hz" "control_rate_hz: 500|control_rate_hz: 125"
                "baud: 115200|baud: 38400")
  string(REPLACE "|" ";" _pair "${_change}")
  list(GET _pair 0 _from)
  list(GET _pair 1 _to)
  string(FIND "${_slow_text}" "${_from}" _at)
  if(_at EQUAL -1)
    message(FATAL_ERROR "models/dc-encoder-robot.yaml has no '${_from}' for the slow-arming fault test")
  endif()
  string(REPLACE "${_from}" "${_to}" _slow_text "${_slow_text}")
endforeach()
file(WRITE ${_slow_spec} "${_slow_text}")
add_custom_target(upright_pil_slow_arming_firmware
  COMMAND $<TARGET_FILE:upright> generate ${_slow_spec} --design ${PROJECT_SOURCE_DIR}/generated/dc-encoder-robot/design.yaml
          --out ${_slow_generated}
  COMMAND $<TARGET_FILE:upright> build ${_slow_spec} --generated ${_slow_generated} --build-dir ${_slow_build}
  BYPRODUCTS ${_slow_elf} ${_slow_build}/config/upright_firmware_config.hpp
  COMMENT "upright generate + build: the 125 Hz DC robot's firmware for the slow-arming fault test"
  VERBATIM)
add_dependencies(upright_pil_slow_arming_firmware upright)
add_executable(upright_pil_faults_slow_arming_tests test_pil_faults_slow_arming.cpp)
add_dependencies(upright_pil_faults_slow_arming_tests upright_pil_slow_arming_firmware upright_pil_seed_firmware)
target_link_libraries(upright_pil_faults_slow_arming_tests PRIVATE upright_board upright_faults upright_spec
                      GTest::gtest_main)
target_compile_definitions(upright_pil_faults_slow_arming_tests PRIVATE
  UPRIGHT_SLOW_SPEC="${_slow_spec}"
  UPRIGHT_SLOW_FIRMWARE="${_slow_elf}"
  UPRIGHT_SLOW_FIRMWARE_CONFIG="${_slow_build}/config/upright_firmware_config.hpp"
  UPRIGHT_SEED_SPEC="${PROJECT_SOURCE_DIR}/models/seed-robot.yaml"
  UPRIGHT_SEED_FIRMWARE_CONFIG="${_seed_build}/config/upright_firmware_config.hpp")
gtest_discover_tests(upright_pil_faults_slow_arming_tests PROPERTIES LABELS "fault" TIMEOUT 120)

# The cycle figures of the spec loader's interrupt-load check
# (upright/firmware_cycles.hpp), measured on the DC robot's firmware: its
# encoder-edge interrupt and its control step. The ELF is built like the
# seed's, from models/dc-encoder-robot.yaml and the committed
# generated/dc-encoder-robot.
set(_dc_build ${CMAKE_CURRENT_BINARY_DIR}/avr/dc-encoder-robot)
set(_dc_elf ${_dc_build}/cmake/upright_firmware.elf)
add_custom_target(upright_pil_dc_firmware
  COMMAND $<TARGET_FILE:upright> build ${PROJECT_SOURCE_DIR}/models/dc-encoder-robot.yaml --build-dir ${_dc_build}
  BYPRODUCTS ${_dc_elf}
  COMMENT "upright build: dc-encoder-robot firmware for the PIL interrupt-cycle tests"
  VERBATIM)
add_dependencies(upright_pil_dc_firmware upright)
add_executable(upright_pil_interrupt_cycles_tests test_pil_interrupt_cycles.cpp)
add_dependencies(upright_pil_interrupt_cycles_tests upright_pil_dc_firmware)
target_link_libraries(upright_pil_interrupt_cycles_tests PRIVATE upright_board upright_spec GTest::gtest_main)
target_compile_definitions(upright_pil_interrupt_cycles_tests PRIVATE
  UPRIGHT_DC_SPEC="${PROJECT_SOURCE_DIR}/models/dc-encoder-robot.yaml"
  UPRIGHT_DC_FIRMWARE="${_dc_elf}")
gtest_discover_tests(upright_pil_interrupt_cycles_tests PROPERTIES LABELS "pil" TIMEOUT 120)

# The command as the issue states it, for both robots: the firmware balances
# from 10 deg after a held start (exit status 1 when it falls or does not settle).
foreach(_robot seed-robot dc-encoder-robot)
  add_test(NAME pil.cli_${_robot}_balances_from_10deg
    COMMAND $<TARGET_FILE:upright> pil ${PROJECT_SOURCE_DIR}/models/${_robot}.yaml --seconds 6 --initial-tilt-deg 10
            --build-dir ${CMAKE_CURRENT_BINARY_DIR}/cli/${_robot})
  set_tests_properties(pil.cli_${_robot}_balances_from_10deg PROPERTIES LABELS "pil;closed_loop" TIMEOUT 300)
endforeach()

# The wiring self-test with the board wired wrong on purpose, on both robots
# (the DC robot's firmware is the interrupt-cycle tests').
add_dependencies(upright_pil_wiring_tests upright_pil_dc_firmware)
target_compile_definitions(upright_pil_wiring_tests PRIVATE
  UPRIGHT_DC_SPEC="${PROJECT_SOURCE_DIR}/models/dc-encoder-robot.yaml"
  UPRIGHT_DC_FIRMWARE="${CMAKE_CURRENT_BINARY_DIR}/avr/dc-encoder-robot/cmake/upright_firmware.elf")
gtest_discover_tests(upright_pil_wiring_tests PROPERTIES LABELS "pil" TIMEOUT 120)
