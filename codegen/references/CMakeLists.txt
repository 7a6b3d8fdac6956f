# Reference controllers on the same nonlinear plant as the tuned cascade:
# LQR state feedback with ideal sensing (weights swept for settling time) and
# the peer firmware's default cascade converted to our units. bench/tune
# measures the tuned cascade against both.
add_library(upright_references
  src/lqr_reference.cpp
  src/lqr_sweep.cpp
  src/peer_defaults.cpp)
target_include_directories(upright_references PUBLIC include)
target_link_libraries(upright_references PUBLIC upright_verify upright_plant upright_controller
  Eigen3::Eigen PRIVATE fmt::fmt)
