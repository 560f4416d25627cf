# s4c-view, the live viewer (`s4c view`): optional, built when GLFW 3 is found (Debian:
# libglfw3-dev). Its own program because its window draws through GLX (libGL, which GLFW loads)
# while every other s4c program renders through OSMesa; one process must not load both
# (live_viewer.h). It links the scenario runners but not the OSMesa renderer:
# no_offscreen_renderer.cc stands in for it, and --as-needed keeps libOSMesa, which s4c::sim's
# link interface names, out of the program's dependencies (tests/CMakeLists.txt checks both).
find_package(glfw3 3.3 QUIET)
if(NOT glfw3_FOUND)
  message(STATUS "s4c-view (the live viewer, `s4c view`): not built: GLFW 3 not found (Debian: apt-get install libglfw3-dev)")
  return()
endif()
message(STATUS "s4c-view (the live viewer, `s4c view`): built, GLFW ${glfw3_VERSION}")
find_package(yaml-cpp REQUIRED)

add_executable(s4c-view s4c_view_main.cc live_viewer.cc no_offscreen_renderer.cc)
target_link_libraries(s4c-view PRIVATE s4c::scenarios glfw CLI11::CLI11 yaml-cpp ${CMAKE_DL_LIBS} s4c_warnings)
target_link_options(s4c-view PRIVATE -Wl,--as-needed)
install(TARGETS s4c-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
