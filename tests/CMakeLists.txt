find_package(GTest REQUIRED)
find_package(orocos_kdl REQUIRED)
include(GoogleTest)

# Cross-check helpers: KDL chains built from urdfdom only, random serial URDFs.
add_library(s4c_test_support STATIC support/kdl_chain.cc support/random_urdf.cc)
target_include_directories(s4c_test_support PUBLIC ${PROJECT_SOURCE_DIR} ${urdfdom_INCLUDE_DIRS}
                           ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(s4c_test_support PUBLIC ${orocos_kdl_LIBRARIES} ${urdfdom_LIBRARIES}
                      Eigen3::Eigen s4c::urdf)

# Every *_test.cc below this folder is one test program. A *_core_test.cc links only the
# real-time library and the URDF loader that builds its models (s4c::core, s4c::urdf): no
# MuJoCo, OSMesa, NLopt or yaml-cpp, which CoreTestsLinkOnlyTheRealTimeLibraries checks in the
# linked program. Every other test links s4c::scenarios.
file(GLOB_RECURSE S4C_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
file(GLOB_RECURSE S4C_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_core_test.cc)
list(REMOVE_ITEM S4C_TEST_SOURCES ${S4C_CORE_TEST_SOURCES})
# The libbarrett backend's tests build in their own folder, only with S4C_WITH_LIBBARRETT.
list(FILTER S4C_TEST_SOURCES EXCLUDE REGEX "/hw/barrett/")
list(FILTER S4C_CORE_TEST_SOURCES EXCLUDE REGEX "/hw/barrett/")
# The live viewer's program tests build only with the viewer (below).
list(FILTER S4C_TEST_SOURCES EXCLUDE REGEX "/viewer/viewer_test\\.cc$")
set(S4C_CORE_TESTS "")
foreach(source ${S4C_CORE_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE s4c::core s4c::urdf GTest::gtest_main s4c_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE S4C_MODELS_DIR="${S4C_MODELS_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  list(APPEND S4C_CORE_TESTS $<TARGET_FILE:${name}>)
endforeach()
# The hardware side's tests link s4c::hw too, which is as free of MuJoCo as s4c::core.
foreach(name packet_core_test udp_link_core_test impairment_core_test relay_core_test relay_program_core_test
             realtime_clock_core_test realtime_setup_core_test log_queue_core_test)
  if(TARGET ${name})
    target_link_libraries(${name} PRIVATE s4c::hw)
  endif()
endforeach()
# The relay program's test runs the program it tests.
if(TARGET relay_program_core_test)
  target_compile_definitions(relay_program_core_test PRIVATE S4C_RELAY_BINARY="$<TARGET_FILE:s4c-relay>")
  add_dependencies(relay_program_core_test s4c-relay)
endif()
if(S4C_CORE_TESTS)
  add_test(NAME Package.CoreTestsLinkOnlyTheRealTimeLibraries
           COMMAND ${CMAKE_COMMAND} "-DREADELF=${CMAKE_READELF}" "-DPROGRAMS=${S4C_CORE_TESTS}"
                   "-DFORBIDDEN=mujoco;OSMesa;nlopt;yaml-cpp;png;GL"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/support/check_needed.cmake)
endif()

foreach(source ${S4C_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE s4c::scenarios s4c_test_support GTest::gtest_main
                        s4c_warnings)
  target_compile_definitions(${name} PRIVATE S4C_MODELS_DIR="${S4C_MODELS_DIR}"
                             S4C_S4C_BINARY="$<TARGET_FILE:s4c>")
  add_dependencies(${name} s4c)
  if(S4C_SANITIZE)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 1800 ENVIRONMENT
                         "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/support/lsan.supp")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endforeach()

# The per-arm program's core (s4c::arm), linked on its own as a hardware build links it before
# its backend: no simulator, no renderer.
add_executable(arm_core_program support/arm_core_program.cc)
target_link_libraries(arm_core_program PRIVATE s4c_arm s4c_warnings)
add_test(NAME Package.ArmProgramCoreLinksNoSimulator
         COMMAND ${CMAKE_COMMAND} "-DREADELF=${CMAKE_READELF}" "-DPROGRAMS=$<TARGET_FILE:arm_core_program>"
                 "-DFORBIDDEN=mujoco;OSMesa;GL;png"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/support/check_needed.cmake)

# The per-arm program's tests run its core with the sim backend.
if(TARGET arm_program_test)
  target_link_libraries(arm_program_test PRIVATE s4c_arm_sim)
endif()

# The loop bench runs as a program.
if(TARGET loop_bench_test)
  target_compile_definitions(loop_bench_test PRIVATE S4C_LOOP_BENCH_BINARY="$<TARGET_FILE:s4c-loop-bench>")
  add_dependencies(loop_bench_test s4c-loop-bench)
endif()

# The package test installs this build tree and runs the installed program and the scripts.
set(package_test_definitions S4C_SOURCE_DIR="${PROJECT_SOURCE_DIR}" S4C_BINARY_DIR="${PROJECT_BINARY_DIR}"
    S4C_CMAKE_COMMAND="${CMAKE_COMMAND}" S4C_CMAKE_GENERATOR="${CMAKE_GENERATOR}")
set_source_files_properties(scenarios/package_test.cc PROPERTIES COMPILE_DEFINITIONS "${package_test_definitions}")

# The URDFs are generated: fail if they and their generator drift apart.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME UrdfProvenance.CommittedUrdfsMatchTheirGenerator
           COMMAND ${CMAKE_COMMAND} -DPYTHON=${Python3_EXECUTABLE}
                   -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/urdf_provenance
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/support/check_urdf_provenance.cmake)
endif()

if(S4C_WITH_LIBBARRETT)
  add_subdirectory(hw/barrett)
endif()

# The deployment's end-to-end tests (tests/e2e): s4c-arm processes with simulated arms in real
# time, through s4c-relay, on localhost; label e2e (`ctest -L e2e`), in the default run too: the
# arms mostly wait for their deadlines (one arm's MuJoCo step per 2 ms cycle), so two e2e tests
# side by side (ctest -j2) take the label to some 28 s.
find_package(nlohmann_json 3 REQUIRED)
add_executable(deployment_e2e e2e/deployment_e2e.cc)
target_link_libraries(deployment_e2e PRIVATE s4c_arm_sim s4c::scenarios yaml-cpp nlohmann_json::nlohmann_json GTest::gtest_main
                      s4c_warnings)
target_compile_definitions(deployment_e2e PRIVATE S4C_MODELS_DIR="${S4C_MODELS_DIR}" S4C_ARM_BINARY="$<TARGET_FILE:s4c-arm>"
                           S4C_RELAY_BINARY="$<TARGET_FILE:s4c-relay>")
add_dependencies(deployment_e2e s4c-arm s4c-relay)
gtest_discover_tests(deployment_e2e DISCOVERY_TIMEOUT 60 PROPERTIES LABELS e2e TIMEOUT 120)

# The bad-input probes and the YAML fuzz (tests/bad_input) call the deployment and relay loaders
# too, which live in the per-arm program's library.
foreach(name bad_input_test yaml_fuzz_test)
  if(TARGET ${name})
    target_link_libraries(${name} PRIVATE s4c_arm)
  endif()
endforeach()

# The live viewer (viewer/, built when GLFW 3 is found): its window tests run `s4c view` under
# xvfb-run (label viewer; they skip, saying why, without xvfb-run), and the program must not
# load OSMesa or EGL beside the window's GLX (viewer/live_viewer.h).
if(TARGET s4c-view)
  add_executable(viewer_test viewer/viewer_test.cc)
  target_link_libraries(viewer_test PRIVATE GTest::gtest_main PNG::PNG s4c_warnings)
  target_compile_definitions(viewer_test PRIVATE S4C_S4C_BINARY="$<TARGET_FILE:s4c>")
  add_dependencies(viewer_test s4c s4c-view)
  gtest_discover_tests(viewer_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS viewer TIMEOUT 300)
  add_test(NAME Package.ViewerLinksNeitherOsmesaNorEgl
           COMMAND ${CMAKE_COMMAND} "-DREADELF=${CMAKE_READELF}" "-DPROGRAMS=$<TARGET_FILE:s4c-view>"
                   "-DFORBIDDEN=OSMesa;EGL"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/support/check_needed.cmake)
  set_tests_properties(Package.ViewerLinksNeitherOsmesaNorEgl PROPERTIES LABELS viewer)
endif()
