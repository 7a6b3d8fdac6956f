# Runs `upright check SPEC` and asserts its exit status and a fragment of its output.
execute_process(COMMAND ${UPRIGHT} check ${SPEC}
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL EXPECT_STATUS)
  message(FATAL_ERROR "exit status ${status}, expected ${EXPECT_STATUS}\nstdout: ${out}\nstderr: ${err}")
endif()

# Fails unless `text`, printed on `stream_name`, holds `fragment`.
function(expect_fragment stream_name text fragment)
  string(FIND "${text}" "${fragment}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${stream_name} lacks '${fragment}':\n${text}")
  endif()
endfunction()

if(DEFINED EXPECT_STDERR)
  expect_fragment(stderr "${err}" "${EXPECT_STDERR}")
  if(NOT out STREQUAL "")
    message(FATAL_ERROR "a failed check printed to stdout:\n${out}")
  endif()
endif()
if(DEFINED EXPECT_STDOUT)
  expect_fragment(stdout "${out}" "${EXPECT_STDOUT}")
endif()
