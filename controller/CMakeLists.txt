add_library(s4c_controller
  common.cc
  model/robot_model.cc
  model/dynamics.cc
  estimation/filters.cc
  teleop/joint_pid.cc
  teleop/joint_hold.cc
  teleop/link.cc
  teleop/supervisor.cc
  teleop/arm_side.cc
  estimation/external_torque.cc
  ident/regressor.cc
  ident/base_parameters.cc
  ident/signal.cc
  ident/excitation.cc
  ident/estimation.cc
)
add_library(s4c::controller ALIAS s4c_controller)
target_include_directories(s4c_controller PUBLIC ${PROJECT_SOURCE_DIR})
find_package(NLopt REQUIRED)
target_link_libraries(s4c_controller
  PUBLIC Eigen3::Eigen
  PRIVATE ${urdfdom_LIBRARIES} console_bridge::console_bridge NLopt::nlopt s4c_warnings)
target_include_directories(s4c_controller PRIVATE ${urdfdom_INCLUDE_DIRS})
