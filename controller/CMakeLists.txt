# The controller library, in four parts so that each program links only what it uses:
#   s4c::core   the real-time path and the model data it needs: dynamics, estimation, teleop,
#               the plant description, the regressor (Eigen only; no simulator; the only file I/O
#               is writing outputs: the log's writers through io/atomic_file)
#   s4c::urdf   RobotModel from URDF files (urdfdom)
#   s4c::ident  identification: excitation optimization, offline signal processing, estimation (NLopt)
#   s4c::io     arm, plant and identified-parameter files (yaml-cpp)
add_library(s4c_core
  common.cc
  plant.cc
  model/robot_model.cc
  model/dynamics.cc
  estimation/filters.cc
  estimation/external_torque.cc
  teleop/joint_pid.cc
  teleop/joint_hold.cc
  teleop/link.cc
  teleop/link_life.cc
  teleop/passivity.cc
  teleop/supervisor.cc
  teleop/arm_side.cc
  teleop/registry.cc
  run/link.cc
  run/log.cc
  io/atomic_file.cc
  io/input_size.cc
  run/run_loop.cc
  run/fake_arm.cc
  ident/regressor.cc
  ident/base_parameters.cc
  ident/fourier_trajectory.cc
  analysis/linear_loop.cc
)
add_library(s4c::core ALIAS s4c_core)
target_include_directories(s4c_core PUBLIC $<BUILD_INTERFACE:${S4C_BUILD_INCLUDE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(s4c_core PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:s4c_warnings>)

add_library(s4c_urdf model/urdf_model.cc)
add_library(s4c::urdf ALIAS s4c_urdf)
target_link_libraries(s4c_urdf PUBLIC s4c_core
                      PRIVATE urdfdom::urdfdom_model console_bridge::console_bridge
                              $<BUILD_INTERFACE:s4c_warnings>)

find_package(NLopt REQUIRED)
add_library(s4c_ident ident/signal.cc ident/excitation.cc ident/estimation.cc)
add_library(s4c::ident ALIAS s4c_ident)
target_link_libraries(s4c_ident PUBLIC s4c_core PRIVATE NLopt::nlopt $<BUILD_INTERFACE:s4c_warnings>)

add_library(s4c_io io/yaml_fields.cc io/archive.cc io/arm_file.cc io/parameter_file.cc)
add_library(s4c::io ALIAS s4c_io)
target_link_libraries(s4c_io PUBLIC s4c_core yaml-cpp
                      PRIVATE s4c_urdf  # the arm file checks its chain and home against the URDF
                      $<BUILD_INTERFACE:s4c_warnings>)
