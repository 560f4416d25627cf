find_package(Threads REQUIRED)
add_library(s4c_sim
  mjcf_from_urdf.cc
  world.cc
  physics_profile.cc
  door.cc
  door_hand.cc
  video_writer.cc
  offscreen_renderer.cc
  png_writer.cc
  camera_check.cc
  render_worker.cc
)
add_library(s4c::sim ALIAS s4c_sim)
target_link_libraries(s4c_sim
  PUBLIC s4c::core s4c::urdf $<BUILD_INTERFACE:s4c_mujoco> $<INSTALL_INTERFACE:s4c::mujoco>
  PUBLIC Threads::Threads
  PRIVATE urdfdom::urdfdom_model PkgConfig::OSMESA PNG::PNG ${CMAKE_DL_LIBS}
          $<BUILD_INTERFACE:s4c_warnings>)
