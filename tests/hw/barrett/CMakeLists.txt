# The libbarrett backend's tests (built with -DS4C_WITH_LIBBARRETT=ON only), no arm needed:
# the adapter runs on a graph of libbarrett systems stepped by systems::ManualExecutionManager.
# The files that include libbarrett (wam_bench.cc) are C++14, like the backend's own; the
# adapter and session tests are C++14 too, to keep their interfaces honest; the backend test is C++17 (s4c).
add_library(s4c_barrett_tests14 OBJECT wam_bench.cc wam_adapter_test.cc wam_session_test.cc)
set_target_properties(s4c_barrett_tests14 PROPERTIES CXX_STANDARD 14 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_include_directories(s4c_barrett_tests14 PRIVATE ${S4C_BUILD_INCLUDE_DIR})
target_link_libraries(s4c_barrett_tests14 PRIVATE s4c_libbarrett GTest::gtest s4c_warnings)
# libbarrett's own arm configuration files, installed with it (scripts/build_libbarrett).
target_compile_definitions(s4c_barrett_tests14 PRIVATE S4C_BARRETT_CONFIG="${Barrett_DIR}/config/default.conf")

add_executable(barrett_backend_test wam_backend_test.cc arm_barrett_program_test.cc $<TARGET_OBJECTS:s4c_barrett_tests14>)
target_include_directories(barrett_backend_test PRIVATE ${PROJECT_SOURCE_DIR})
# The program s4c-arm-barrett, run as a user runs it (arm_barrett_program_test.cc).
target_compile_definitions(barrett_backend_test PRIVATE S4C_ARM_BARRETT_BINARY="$<TARGET_FILE:s4c-arm-barrett>"
                           S4C_MODELS_DIR="${S4C_MODELS_DIR}" S4C_BARRETT_CONFIG_DIR="${Barrett_DIR}/config")
add_dependencies(barrett_backend_test s4c-arm-barrett)
target_link_libraries(barrett_backend_test PRIVATE s4c::barrett GTest::gtest_main s4c_warnings)
gtest_discover_tests(barrett_backend_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS barrett)

# s4c-arm-barrett is s4c::arm plus the barrett backend: no simulator, no renderer.
add_test(NAME Package.ArmBarrettLinksNoSimulator
         COMMAND ${CMAKE_COMMAND} "-DREADELF=${CMAKE_READELF}" "-DPROGRAMS=$<TARGET_FILE:s4c-arm-barrett>"
                 "-DFORBIDDEN=mujoco;OSMesa;GL;png"
                 -P ${PROJECT_SOURCE_DIR}/tests/support/check_needed.cmake)
set_tests_properties(Package.ArmBarrettLinksNoSimulator PROPERTIES LABELS barrett)
