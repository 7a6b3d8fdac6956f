# Fixed-point analysis of the controller design, template rendering and the
# SIL comparison of generated code against the reference controller.
add_library(upright_fixedpoint
  src/fixed_atan.cpp
  src/fixed_point_plan.cpp
  src/generate.cpp
  src/sil.cpp
  src/sil_registry.cpp)
target_include_directories(upright_fixedpoint PUBLIC include)
target_link_libraries(upright_fixedpoint PUBLIC upright_controller upright_spec PRIVATE upright_mustache fmt::fmt)
target_compile_definitions(upright_fixedpoint PUBLIC UPRIGHT_TEMPLATES_DIR="${PROJECT_SOURCE_DIR}/templates")

# The committed generated code of every robot, compiled for the host with its
# SIL adapter. Link `upright_sil_generated` to reach them all by name
# (make_generated_controller); each is also a target upright_generated_<id>.
add_library(upright_sil_generated INTERFACE)
target_link_libraries(upright_sil_generated INTERFACE upright_fixedpoint)
file(GLOB UPRIGHT_GENERATED_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/generated/*)
set(UPRIGHT_GENERATED_ROBOTS "")
foreach(dir IN LISTS UPRIGHT_GENERATED_DIRS)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/controller.cpp)
    get_filename_component(robot ${dir} NAME)
    string(MAKE_C_IDENTIFIER ${robot} id)
    add_library(upright_generated_${id} OBJECT ${dir}/controller.cpp adapter/generated_adapter.cpp)
    target_include_directories(upright_generated_${id} PRIVATE ${dir})
    target_compile_definitions(upright_generated_${id} PRIVATE
      UPRIGHT_GENERATED_NAMESPACE=${id} UPRIGHT_GENERATED_ROBOT="${robot}")
    target_link_libraries(upright_generated_${id} PUBLIC upright_fixedpoint)
    target_sources(upright_sil_generated INTERFACE $<TARGET_OBJECTS:upright_generated_${id}>)
    add_dependencies(upright_sil_generated upright_generated_${id})
    list(APPEND UPRIGHT_GENERATED_ROBOTS ${robot})
  endif()
endforeach()
set_property(GLOBAL PROPERTY UPRIGHT_GENERATED_ROBOTS ${UPRIGHT_GENERATED_ROBOTS})
