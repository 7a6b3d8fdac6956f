cmake_minimum_required(VERSION 3.25)
project(upright VERSION 0.1.0 DESCRIPTION "Model-based design for two-wheeled self-balancing robots on AVR" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

include(cmake/Dependencies.cmake)

add_compile_options(-Wall -Wextra)

enable_testing()
include(GoogleTest)
include(cmake/UprightTesting.cmake)

add_subdirectory(models)
add_subdirectory(codegen)
add_subdirectory(tests)
add_subdirectory(bench)
