find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.74 REQUIRED)  # Boost.Math (header-only): Student's t for Welch's test

add_library(s4c_scenarios
  config.cc
  hold_run.cc
  identification.cc
  identification_report.cc
  parameter_file.cc
  bilateral.cc
  experiment_config.cc
  trial.cc
  scoring.cc
  format.cc
  progress.cc
  claims.cc
  evaluation.cc
  door_config.cc
  door_trial.cc
  door_scoring.cc
  door_report.cc
  reproduce.cc
)
add_library(s4c::scenarios ALIAS s4c_scenarios)
target_link_libraries(s4c_scenarios
  PUBLIC s4c::sim s4c::io s4c::ident s4c::urdf nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp Boost::headers s4c_warnings)
target_compile_definitions(s4c_scenarios PRIVATE S4C_MODELS_DIR="${S4C_MODELS_DIR}")

add_executable(s4c cli/s4c_main.cc)
target_link_libraries(s4c PRIVATE s4c::scenarios CLI11::CLI11 nlohmann_json::nlohmann_json
                      ${urdfdom_LIBRARIES} s4c_warnings)
target_include_directories(s4c PRIVATE ${urdfdom_INCLUDE_DIRS})
