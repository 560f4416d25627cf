# A user-written controller built against the installed s4c package:
#   cmake -S examples/own_controller -B build-example -DCMAKE_PREFIX_PATH=<s4c prefix>
cmake_minimum_required(VERSION 3.22)
project(s4c_own_controller LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(s4c 0.1 REQUIRED)
add_executable(damped_four_channel damped_four_channel.cc)
target_link_libraries(damped_four_channel PRIVATE s4c::scenarios)
