# One corpus robot from its spec alone: `upright all SPEC` passes every stage,
# or its tune exits 1 with an achievable copy and `upright all` passes every
# stage on the copy, which stamps its HEX as verified. Outputs go to OUT (the
# build folder), never the repository.
function(upright_all spec stage_out)
  get_filename_component(name ${spec} NAME_WE)
  execute_process(COMMAND ${UPRIGHT} all ${spec} --generated ${OUT}/generated --build-dir ${OUT}/avr-${name}
                          --report ${OUT}/${name}.html --no-trace
    RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REGEX MATCHALL "upright all: \\[[0-9]/[0-9]\\][^\n]*(passed|FAILED|skipped|not run)[^\n]*" stages "${err}")
  string(REPLACE ";" "\n" stages "${stages}")
  message(STATUS "upright all ${spec}: exit ${status}\n${stages}")
  set(stamp ${OUT}/avr-${name}/cmake/upright_firmware.hex.verified.yaml)
  if(status EQUAL 0 AND NOT EXISTS ${stamp})
    message(FATAL_ERROR "${spec}: every stage passed and `upright all` left no verification stamp ${stamp}")
  endif()
  set(${stage_out} "${status}" PARENT_SCOPE)
  set(last_stderr "${err}" PARENT_SCOPE)
endfunction()

# README.md's corpus table says what the run reached: the row whose first
# cell is the robot, its third cell the stage.
function(expect_readme_row robot reached)
  file(STRINGS ${README} rows REGEX "^\\| ${robot} \\|")
  if(NOT rows)
    message(FATAL_ERROR "README.md has no corpus row for ${robot}")
  endif()
  list(GET rows 0 row)
  string(REGEX MATCH "^\\|[^|]*\\|[^|]*\\| *([^|]*[^ |]) *\\|" matched "${row}")
  if(NOT CMAKE_MATCH_1 STREQUAL reached)
    message(FATAL_ERROR "README.md's corpus row for ${robot} says '${CMAKE_MATCH_1}'; this run: '${reached}'")
  endif()
endfunction()

get_filename_component(robot ${SPEC} NAME_WE)
file(REMOVE_RECURSE ${OUT})
upright_all(${SPEC} status)
if(status EQUAL 0)
  expect_readme_row(${robot} "every stage")
  return()
endif()
set(copy ${OUT}/generated/${robot}/achievable.yaml)
string(FIND "${last_stderr}" "[1/8] tune FAILED" tune_failed)
if(NOT status EQUAL 1 OR tune_failed EQUAL -1 OR NOT EXISTS ${copy})
  message(FATAL_ERROR "${SPEC}: upright all exited ${status} past the tune stage, or without an achievable copy")
endif()
upright_all(${copy} status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${SPEC}: upright all on its achievable copy ${copy} exited ${status}")
endif()
expect_readme_row(${robot} "tune fails, copy passes every stage")
