# The Simbody plant: multibody robot, motor laws, linearisation, LQR runs.
add_library(upright_plant
  src/actuator_laws.cpp
  src/plant.cpp
  src/linearize.cpp
  src/lqr.cpp
  src/closed_loop.cpp)
target_include_directories(upright_plant PUBLIC include)
target_link_libraries(upright_plant PUBLIC upright_spec upright_sensors Eigen3::Eigen PRIVATE upright_simbody)
