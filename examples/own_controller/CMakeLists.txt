# 4c-DC with damping on the leader: a user-written controller, registered under its own name and
# evaluated with the library's scenarios, scoring and report (README.md).
add_executable(damped_four_channel damped_four_channel.cc)
target_link_libraries(damped_four_channel PRIVATE s4c::scenarios)
# The installed share/s4c, where the scenario and model files are (s4cConfig.cmake sets s4c_DATA_DIR).
target_compile_definitions(damped_four_channel PRIVATE S4C_DATA_DIR="${s4c_DATA_DIR}")
