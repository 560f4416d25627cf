find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.74 REQUIRED)  # Boost.Math (header-only): Student's t for Welch's test

add_library(s4c_scenarios
  config.cc
  data_paths.cc
  hold_run.cc
  memory.cc
  identification.cc
  identification_report.cc
  parameter_file.cc
  bilateral.cc
  experiment_config.cc
  trial.cc
  scoring.cc
  format.cc
  progress.cc
  jobs.cc
  shard.cc
  claims.cc
  evaluation.cc
  door_config.cc
  door_trial.cc
  door_scoring.cc
  door_report.cc
  door_sweep.cc
  delay_sweep.cc
  reproduce.cc
  group_log.cc
  replay.cc
  spectrum.cc
  stability.cc
  soak.cc
)
add_library(s4c::scenarios ALIAS s4c_scenarios)
target_link_libraries(s4c_scenarios
  PUBLIC s4c::sim s4c::io s4c::ident s4c::urdf nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp $<BUILD_INTERFACE:Boost::headers> $<BUILD_INTERFACE:s4c_warnings>)
# Where an installed s4c keeps its data, the last place data_paths.cc looks (an install
# location, never the source tree).
set_source_files_properties(data_paths.cc PROPERTIES
  COMPILE_DEFINITIONS S4C_INSTALL_FULL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/s4c")

add_executable(s4c cli/s4c_main.cc)
target_link_libraries(s4c PRIVATE s4c::scenarios CLI11::CLI11 nlohmann_json::nlohmann_json
                      ${urdfdom_LIBRARIES} s4c_warnings)
target_include_directories(s4c PRIVATE ${urdfdom_INCLUDE_DIRS})
