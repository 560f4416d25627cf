# The hardware side. s4c::hw is what a program on the robot's computer links besides s4c::core:
# the UDP link and its packet, the real-time clock and thread setup, the log queue (Eigen, POSIX
# sockets and threads: no MuJoCo, no OSMesa). The libbarrett backend is optional:
# libbarrett is not a Debian package, so it is built only where it is installed
# (-DS4C_WITH_LIBBARRETT=ON).
add_library(s4c_hw
  packet.cc
  udp_link.cc
  realtime_clock.cc
  realtime_setup.cc
  log_queue.cc
)
add_library(s4c::hw ALIAS s4c_hw)
find_package(Threads REQUIRED)
target_link_libraries(s4c_hw PUBLIC s4c::core Threads::Threads PRIVATE $<BUILD_INTERFACE:s4c_warnings>)

if(S4C_WITH_LIBBARRETT)
  find_package(Barrett REQUIRED)
  message(FATAL_ERROR "S4C_WITH_LIBBARRETT: the libbarrett backend is not written yet")
endif()

# How well this machine keeps the 2 ms cycle: the real-time clock with a bilateral pair's cycle
# as its workload (hw/loop_bench.cc). Links no MuJoCo either.
add_executable(s4c-loop-bench loop_bench.cc)
target_link_libraries(s4c-loop-bench PRIVATE s4c::hw s4c::io s4c::urdf CLI11::CLI11 s4c_warnings)
install(TARGETS s4c-loop-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The per-arm program (issue 11): its core, s4c::arm (the deployment file, one arm side on the
# UDP link, the real-time loop and thread, the log queue, the summary; no MuJoCo, no OSMesa),
# and the `sim` backend in a library of its own (a MuJoCo world with this side's arm alone,
# paced in real time), so that a hardware program is the core plus its own backend.
add_library(s4c_arm deployment.cc arm_program.cc arm_cli.cc)
add_library(s4c::arm ALIAS s4c_arm)
target_link_libraries(s4c_arm PUBLIC s4c::hw s4c::io s4c::urdf CLI11::CLI11 PRIVATE $<BUILD_INTERFACE:s4c_warnings>)

add_library(s4c_arm_sim sim_backend.cc)
add_library(s4c::arm_sim ALIAS s4c_arm_sim)
target_link_libraries(s4c_arm_sim PUBLIC s4c_arm s4c::scenarios PRIVATE $<BUILD_INTERFACE:s4c_warnings>)

add_executable(s4c-arm arm_main.cc)
target_link_libraries(s4c-arm PRIVATE s4c_arm_sim s4c_warnings)
install(TARGETS s4c-arm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
