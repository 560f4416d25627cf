# The hardware side. s4c::hw is what a program on the robot's computer links besides s4c::core:
# the UDP link and its packet, the real-time clock and thread setup, the log queue (Eigen, POSIX
# sockets and threads: no MuJoCo, no OSMesa), and the network impairment relay that stands in for
# netem between two arm processes. The libbarrett backend is optional: libbarrett is not a Debian
# package, so it is built only where it is installed (-DS4C_WITH_LIBBARRETT=ON; docs/libbarrett.md).
add_library(s4c_hw
  packet.cc
  udp_link.cc
  impairment.cc
  relay.cc
  realtime_clock.cc
  realtime_setup.cc
  log_queue.cc
)
add_library(s4c::hw ALIAS s4c_hw)
find_package(Threads REQUIRED)
target_link_libraries(s4c_hw PUBLIC s4c::core Threads::Threads PRIVATE $<BUILD_INTERFACE:s4c_warnings>)

# s4c-relay: the relay between two arm processes (docs/relay.md). yaml-cpp for its --config
# file, no MuJoCo.
find_package(nlohmann_json 3 REQUIRED)
add_executable(s4c-relay relay_main.cc)
target_link_libraries(s4c-relay PRIVATE s4c::hw s4c::io CLI11::CLI11 nlohmann_json::nlohmann_json s4c_warnings)
install(TARGETS s4c-relay RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(S4C_WITH_LIBBARRETT)
  # libbarrett installs a variables-only package (share/barrett/barrett-config.cmake):
  # scripts/build_libbarrett TARBALL PREFIX builds one into PREFIX.
  find_package(Barrett CONFIG)
  if(NOT Barrett_FOUND)
    message(FATAL_ERROR "S4C_WITH_LIBBARRETT: libbarrett not found. Build it with "
            "`scripts/build_libbarrett <libbarrett-3.0.1.tar.xz> <prefix>` and pass "
            "-DCMAKE_PREFIX_PATH=<prefix> (or -DBarrett_DIR=<prefix>/share/barrett)")
  endif()
  find_library(S4C_BARRETT_LIBRARY barrett HINTS ${BARRETT_LIBRARY_DIRS} NO_DEFAULT_PATH)
  if(NOT S4C_BARRETT_LIBRARY)
    message(FATAL_ERROR "S4C_WITH_LIBBARRETT: ${Barrett_DIR}/barrett-config.cmake names "
            "BARRETT_LIBRARY_DIRS='${BARRETT_LIBRARY_DIRS}', which hold no libbarrett.so")
  endif()
  set(s4c_barrett_deps ${BARRETT_LIBRARIES})
  list(REMOVE_ITEM s4c_barrett_deps barrett)
  # The package lists /usr/include too; as -isystem it would break libstdc++'s #include_next.
  set(s4c_barrett_includes ${BARRETT_INCLUDE_DIRS})
  list(REMOVE_ITEM s4c_barrett_includes /usr/include)
  add_library(s4c_libbarrett INTERFACE)
  # Its prefix's include/ comes first: it holds the libconfig.h++ with getCSetting() that
  # libbarrett's headers need (see scripts/build_libbarrett).
  target_include_directories(s4c_libbarrett SYSTEM INTERFACE ${s4c_barrett_includes})
  target_compile_definitions(s4c_libbarrett INTERFACE ${BARRETT_DEFINITIONS})
  target_link_libraries(s4c_libbarrett INTERFACE ${S4C_BARRETT_LIBRARY} ${s4c_barrett_deps})

  # libbarrett's headers need C++14 (dynamic exception specifications), s4c's C++17: only the
  # files that include libbarrett are C++14, and they include no s4c header but the
  # C++14-clean hw/barrett/wam_cycle.h and wam_session.h.
  add_library(s4c_barrett14 OBJECT barrett/wam_session.cc)
  set_target_properties(s4c_barrett14 PROPERTIES CXX_STANDARD 14 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_include_directories(s4c_barrett14 PUBLIC $<BUILD_INTERFACE:${S4C_BUILD_INCLUDE_DIR}>)
  target_link_libraries(s4c_barrett14 PUBLIC s4c_libbarrett PRIVATE s4c_warnings)

  # s4c::barrett: the backend (ArmBackend, Clock, RunOnWam) on top of it. Not exported: a GPLv3
  # combined work once linked, so it stays a build-tree option.
  add_library(s4c_barrett STATIC
    barrett/wam_backend.cc
    barrett/run_on_wam.cc
    $<TARGET_OBJECTS:s4c_barrett14>
  )
  add_library(s4c::barrett ALIAS s4c_barrett)
  target_link_libraries(s4c_barrett PUBLIC s4c::core s4c_libbarrett PRIVATE s4c_warnings)
endif()

if(S4C_WITH_LIBBARRETT)
  # s4c-arm-barrett: the per-arm program on a WAM, s4c::arm plus the barrett backend (no MuJoCo,
  # no OSMesa). Not installed, as s4c::barrett is not: a GPLv3 combined work.
  add_executable(s4c-arm-barrett barrett/arm_barrett_main.cc barrett/arm_barrett.cc)
  target_link_libraries(s4c-arm-barrett PRIVATE s4c_arm s4c::barrett s4c_warnings)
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
