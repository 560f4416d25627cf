find_package(benchmark REQUIRED)

add_executable(bench_lockstep bench_lockstep.cc)
target_link_libraries(bench_lockstep PRIVATE s4c::scenarios benchmark::benchmark s4c_warnings)

find_package(orocos_kdl REQUIRED)
add_executable(bench_dynamics bench_dynamics.cc ${PROJECT_SOURCE_DIR}/tests/support/kdl_chain.cc)
target_include_directories(bench_dynamics PRIVATE ${PROJECT_SOURCE_DIR} ${urdfdom_INCLUDE_DIRS} ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(bench_dynamics PRIVATE s4c::scenarios benchmark::benchmark ${orocos_kdl_LIBRARIES}
                      ${urdfdom_LIBRARIES} s4c_warnings)

add_executable(bench_identification bench_identification.cc)
target_link_libraries(bench_identification PRIVATE s4c::scenarios benchmark::benchmark s4c_warnings)

add_executable(bench_bilateral_cycle bench_bilateral_cycle.cc)
target_link_libraries(bench_bilateral_cycle PRIVATE s4c::scenarios s4c_warnings)

add_executable(bench_door bench_door.cc)
target_link_libraries(bench_door PRIVATE s4c::scenarios benchmark::benchmark s4c_warnings)

add_executable(bench_render bench_render.cc)
target_link_libraries(bench_render PRIVATE s4c::scenarios s4c_warnings)

add_executable(bench_udp_link bench_udp_link.cc)
target_link_libraries(bench_udp_link PRIVATE s4c::hw s4c_warnings)

add_executable(bench_physics bench_physics.cc)
target_link_libraries(bench_physics PRIVATE s4c::scenarios s4c_warnings)
