add_library(s4c_sim
  mjcf_from_urdf.cc
  world.cc
  door.cc
  video_writer.cc
  offscreen_renderer.cc
)
add_library(s4c::sim ALIAS s4c_sim)
target_link_libraries(s4c_sim
  PUBLIC s4c::core s4c::urdf s4c_mujoco
  PRIVATE ${urdfdom_LIBRARIES} PkgConfig::OSMESA PNG::PNG ${CMAKE_DL_LIBS} s4c_warnings)
target_include_directories(s4c_sim PRIVATE ${urdfdom_INCLUDE_DIRS})
