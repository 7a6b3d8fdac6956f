# A GoogleTest executable whose cases CTest runs under one label:
#   upright_gtest(NAME LABEL label SOURCES file... LIBRARIES lib...
#                 [DEFINITIONS def...] [TIMEOUT seconds])
# gtest_main is linked in.
function(upright_gtest name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "LABEL;TIMEOUT" "SOURCES;LIBRARIES;DEFINITIONS")
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBRARIES} GTest::gtest_main)
  if(arg_DEFINITIONS)
    target_compile_definitions(${name} PRIVATE ${arg_DEFINITIONS})
  endif()
  set(properties LABELS ${arg_LABEL})
  if(arg_TIMEOUT)
    list(APPEND properties TIMEOUT ${arg_TIMEOUT})
  endif()
  gtest_discover_tests(${name} PROPERTIES ${properties})
endfunction()
