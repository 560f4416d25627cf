# The hardware side. s4c::hw is what a program on the robot's computer links besides s4c::core:
# the UDP link and its packet (Eigen and POSIX sockets: no MuJoCo, no OSMesa), and the network
# impairment relay that stands in for netem between two arm processes. The libbarrett backend is
# optional: libbarrett is not a Debian package, so it is built only where it is installed
# (-DS4C_WITH_LIBBARRETT=ON).
add_library(s4c_hw
  packet.cc
  udp_link.cc
  impairment.cc
  relay.cc
)
add_library(s4c::hw ALIAS s4c_hw)
target_link_libraries(s4c_hw PUBLIC s4c::core PRIVATE $<BUILD_INTERFACE:s4c_warnings>)

# s4c-relay: the relay between two arm processes (docs/relay.md). yaml-cpp for its --config
# file, no MuJoCo.
find_package(nlohmann_json 3 REQUIRED)
add_executable(s4c-relay relay_main.cc)
target_link_libraries(s4c-relay PRIVATE s4c::hw s4c::io CLI11::CLI11 nlohmann_json::nlohmann_json s4c_warnings)
install(TARGETS s4c-relay RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(S4C_WITH_LIBBARRETT)
  find_package(Barrett REQUIRED)
  message(FATAL_ERROR "S4C_WITH_LIBBARRETT: the libbarrett backend is not written yet")
endif()
