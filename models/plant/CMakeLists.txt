# The Simbody plant: multibody robot, motor laws, linearisation, LQR runs,
# and the simulate and linearize commands' runs and reports.
add_library(upright_plant
  src/actuator_laws.cpp
  src/plant.cpp
  src/linearize.cpp
  src/lqr.cpp
  src/closed_loop.cpp
  src/simulation.cpp
  src/linear_model_report.cpp)
target_include_directories(upright_plant PUBLIC include)
target_link_libraries(upright_plant PUBLIC upright_spec upright_sensors Eigen3::Eigen PRIVATE upright_simbody)
