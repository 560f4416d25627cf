# Loads an arm file and its URDF from the installed models and prints the gravity torque.
# It links the real-time library, the URDF loader and the file loader only: a program like it
# runs on the robot's computer without MuJoCo or OSMesa.
add_executable(inverse_dynamics inverse_dynamics.cc)
target_link_libraries(inverse_dynamics PRIVATE s4c::core s4c::urdf s4c::io)
# The installed share/s4c, where the default arm file is found (s4cConfig.cmake sets s4c_DATA_DIR).
target_compile_definitions(inverse_dynamics PRIVATE S4C_DATA_DIR="${s4c_DATA_DIR}")
