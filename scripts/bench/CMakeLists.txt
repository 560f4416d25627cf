find_package(benchmark REQUIRED)

add_executable(bench_lockstep bench_lockstep.cc)
target_link_libraries(bench_lockstep PRIVATE s4c::scenarios benchmark::benchmark s4c_warnings)
