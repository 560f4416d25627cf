# Programs built against an installed s4c, the way a researcher's own code is: out of tree,
# through the CMake package only. Build them with
#   cmake --install build --prefix P
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=P && cmake --build build-examples
# (.ci/run does this and runs them from outside the checkout).
cmake_minimum_required(VERSION 3.22)
project(s4c_examples LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(s4c 0.1 REQUIRED)

add_subdirectory(inverse_dynamics)
add_subdirectory(own_controller)
