# The corpus (label corpus): every robot in models/corpus/ through `upright
# all` from its spec alone (run_corpus_robot.cmake). A few minutes a robot.
# CI (scripts/test.sh) runs the robots named here as well (label corpus_ci):
# heavy-37d, among the quickest (README.md's table has every robot's time).
set(UPRIGHT_CORPUS_CI heavy-37d-robot)
file(GLOB UPRIGHT_CORPUS_SPECS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/models/corpus/*.yaml)
foreach(spec IN LISTS UPRIGHT_CORPUS_SPECS)
  get_filename_component(robot ${spec} NAME_WE)
  add_test(NAME corpus.${robot}
    COMMAND ${CMAKE_COMMAND} -DUPRIGHT=$<TARGET_FILE:upright> -DSPEC=${spec} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${robot}
            -DREADME=${PROJECT_SOURCE_DIR}/README.md -P ${CMAKE_CURRENT_SOURCE_DIR}/run_corpus_robot.cmake)
  set(labels corpus)
  if(robot IN_LIST UPRIGHT_CORPUS_CI)
    list(APPEND labels corpus_ci)
  endif()
  set_tests_properties(corpus.${robot} PROPERTIES LABELS "${labels}" TIMEOUT 1200)
endforeach()
