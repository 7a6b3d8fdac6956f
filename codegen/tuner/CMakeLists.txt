# The tuner: the linear loop model and Ipopt over the cascade's gains.
add_library(upright_tuner
  src/loop_model.cpp
  src/tuning_problem.cpp
  src/tuner.cpp
  src/achievable.cpp
  src/loop_response.cpp
  src/tune_outputs.cpp
  src/plant_check.cpp
  src/live_tuning_band.cpp)
target_include_directories(upright_tuner PUBLIC include)
target_link_libraries(upright_tuner PUBLIC upright_spec upright_controller upright_plant upright_sensors Eigen3::Eigen
  PRIVATE upright_fixedpoint PkgConfig::IPOPT fmt::fmt OpenMP::OpenMP_CXX)
