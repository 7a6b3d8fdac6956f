# Fixed-point analysis of the controller design, template rendering and the
# SIL comparison of generated code against the reference controller.
add_library(upright_fixedpoint
  src/fixed_atan.cpp
  src/fixed_point_plan.cpp
  src/generate.cpp
  src/generate_from_design.cpp
  src/sil.cpp
  src/sil_build.cpp)
target_include_directories(upright_fixedpoint PUBLIC include)
target_link_libraries(upright_fixedpoint PUBLIC upright_controller upright_spec PRIVATE upright_mustache fmt::fmt ${CMAKE_DL_LIBS})
target_compile_definitions(upright_fixedpoint PUBLIC UPRIGHT_TEMPLATES_DIR="${PROJECT_SOURCE_DIR}/templates")

# The fixed-point arithmetic every generated controller shares
# (templates/static/), built once for the host: its tests link it. SIL
# compiles it with each robot's controller.cpp (sil_build.cpp), the firmware
# build and bench/pil for the AVR.
set(UPRIGHT_STATIC_DIR ${PROJECT_SOURCE_DIR}/templates/static CACHE INTERNAL "")
add_library(upright_fixed_arith STATIC ${UPRIGHT_STATIC_DIR}/fixed_arith.cpp)
target_include_directories(upright_fixed_arith PUBLIC ${UPRIGHT_STATIC_DIR})

# SIL compiles a robot's generated code with the adapter at run time
# (sil_build.cpp), with this build's host compiler and flags, into a cache
# under the build folder: every robot, committed or new, the same way.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _build_type)
set(_sil_flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_build_type}} -std=c++${CMAKE_CXX_STANDARD} -Wall -Wextra")
set(_sil_include_dirs "")
foreach(dir ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/codegen/controller/include
            ${PROJECT_SOURCE_DIR}/models/spec/include)
  string(APPEND _sil_include_dirs "\"${dir}\",")
endforeach()
target_compile_definitions(upright_fixedpoint PRIVATE
  UPRIGHT_SIL_CXX="${CMAKE_CXX_COMPILER}" UPRIGHT_SIL_CXX_FLAGS="${_sil_flags}"
  UPRIGHT_SIL_INCLUDE_DIRS=${_sil_include_dirs}
  UPRIGHT_SIL_ADAPTER="${CMAKE_CURRENT_SOURCE_DIR}/adapter/generated_adapter.cpp"
  UPRIGHT_SIL_CACHE_DIR="${PROJECT_BINARY_DIR}/sil-cache")
