add_executable(upright
  main.cpp
  cmd_check.cpp
  cmd_tune.cpp
  cmd_generate.cpp
  cmd_build.cpp
  cmd_flash.cpp
  cmd_linearize.cpp
  cmd_simulate.cpp
  cmd_verify.cpp
  cmd_pil.cpp
  cmd_blackbox.cpp
  cmd_replay.cpp
  cmd_campaign.cpp
  cmd_monitor.cpp)
target_compile_definitions(upright PRIVATE UPRIGHT_VERSION="${PROJECT_VERSION}")
target_link_libraries(upright PRIVATE upright_spec upright_cli11 fmt::fmt)
set_target_properties(upright PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(upright PRIVATE upright_fixedpoint)
target_link_libraries(upright PRIVATE upright_tuner)
target_link_libraries(upright PRIVATE upright_avr_build)
target_link_libraries(upright PRIVATE upright_plant)
target_link_libraries(upright PRIVATE upright_verify)
target_link_libraries(upright PRIVATE upright_board)
target_link_libraries(upright PRIVATE upright_groundstation)
# upright all: the pipeline, its fault matrix and report.
target_sources(upright PRIVATE cmd_all.cpp)
target_link_libraries(upright PRIVATE upright_faults upright_report_collect)
target_compile_definitions(upright PRIVATE UPRIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(upright PRIVATE upright_campaign)
