# The report of `upright all`: the data model and its HTML/SVG rendering
# (upright_report, light: a test fills the model directly), and the code that
# fills the model from the pipeline's results (upright_report_collect).
add_library(upright_report
  src/svg_plot.cpp
  src/render_html.cpp)
target_include_directories(upright_report PUBLIC include PRIVATE src)
target_link_libraries(upright_report PRIVATE upright_mustache fmt::fmt)
target_compile_definitions(upright_report PRIVATE UPRIGHT_TEMPLATES_DIR="${PROJECT_SOURCE_DIR}/templates")

add_library(upright_report_collect
  src/report_collect.cpp
  src/traceability.cpp)
target_include_directories(upright_report_collect PUBLIC include)
target_link_libraries(upright_report_collect PUBLIC upright_report upright_verify upright_faults upright_fixedpoint
  upright_avr_build upright_tuner PRIVATE yaml-cpp fmt::fmt)
