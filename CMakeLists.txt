cmake_minimum_required(VERSION 3.22)
project(s4c VERSION 0.1.0 LANGUAGES CXX)

# Sensorless four-channel bilateral teleoperation testbed. Libraries:
#   s4c::core, s4c::urdf, s4c::ident, s4c::io   (controller/: see controller/CMakeLists.txt)
#   s4c::sim         (MuJoCo scene, simulated arms, lockstep world, OSMesa renderer)
#   s4c::hw          (hardware side; the libbarrett backend behind S4C_WITH_LIBBARRETT)
#   s4c::scenarios   (scenario runners, scoring, reports, the s4c command line)
#   s4c-view         (the live viewer, optional: GLFW 3; viewer/CMakeLists.txt)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(S4C_BUILD_TESTS "Build the GoogleTest suite" ON)
option(S4C_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(S4C_WITH_LIBBARRETT "Build the libbarrett hardware backend (needs libbarrett)" OFF)
set(S4C_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

add_library(s4c_warnings INTERFACE)
target_compile_options(s4c_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wcast-align -Wunused -Woverloaded-virtual)
if(S4C_SANITIZE)
  add_compile_options(-fsanitize=${S4C_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${S4C_SANITIZE})
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)
# Debian's mujoco::mujoco target names /usr/include/libqhull_r, which only libqhull-dev
# creates; link the library directly instead of dragging that package in.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
add_library(s4c_mujoco INTERFACE)
target_include_directories(s4c_mujoco INTERFACE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(s4c_mujoco INTERFACE ${MUJOCO_LIBRARY})
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# Public headers are included as <s4c/controller/...>, <s4c/sim/...>, <s4c/scenarios/...>. The
# build tree gets an include root with those names (links to the source folders); the install
# tree has the same layout under include/.
set(S4C_BUILD_INCLUDE_DIR ${CMAKE_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${S4C_BUILD_INCLUDE_DIR}/s4c)
foreach(part controller sim scenarios hw viewer)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${part} ${S4C_BUILD_INCLUDE_DIR}/s4c/${part} SYMBOLIC)
endforeach()

# The build tree has the install layout: programs in bin/, data in share/s4c/ (links to the
# source folders), so a built program finds its data the way an installed one does, relative
# to its own location (scenarios/data_paths.h).
if(NOT CMAKE_RUNTIME_OUTPUT_DIRECTORY)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR})
endif()
set(S4C_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/s4c)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/${S4C_INSTALL_DATADIR})
foreach(part models scenarios scripts)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${part} ${CMAKE_BINARY_DIR}/${S4C_INSTALL_DATADIR}/${part} SYMBOLIC)
endforeach()
# The source models/ folder, for the tests only (the libraries and programs use data_paths.h).
set(S4C_MODELS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/models")

add_subdirectory(controller)
add_subdirectory(sim)
add_subdirectory(hw)
add_subdirectory(scenarios)
add_subdirectory(viewer)

include(cmake/install.cmake)

if(S4C_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(S4C_BUILD_BENCHMARKS)
  add_subdirectory(scripts/bench)
endif()
