find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB DEMCRETE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(demcrete_tests ${DEMCRETE_TEST_SOURCES})
target_link_libraries(demcrete_tests PRIVATE demcrete_lib GTest::gtest GTest::gtest_main)
target_compile_definitions(demcrete_tests PRIVATE
  DEMCRETE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DEMCRETE_BINARY="$<TARGET_FILE:demcrete>")
add_dependencies(demcrete_tests demcrete)
gtest_discover_tests(demcrete_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Command-line tests: run the real binary (exit status, error lines, output files).
file(GLOB DEMCRETE_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_*.sh)
# "long": minutes of simulation, run in the Release pass only (.ci/run skips them
# under the sanitizers, where they would take half an hour; the same code paths run
# there through the shorter tests).
set(DEMCRETE_LONG_CLI_TESTS test_specimens test_plots test_calibrate test_impact test_kill test_checkpoint_impact
    test_digests_long
    test_ballistic_limit)
foreach(script ${DEMCRETE_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  # Several MPI ranks (mpirun): only in a build with MPI, labelled mpi.
  if(name STREQUAL "test_mpi" AND NOT DEMCRETE_WITH_MPI)
    continue()
  endif()
  add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:demcrete> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${name} PROPERTIES TIMEOUT 1200)
  if(name IN_LIST DEMCRETE_LONG_CLI_TESTS)
    set_tests_properties(cli.${name} PROPERTIES LABELS long)
  endif()
  if(name STREQUAL "test_mpi")
    set_tests_properties(cli.${name} PROPERTIES LABELS mpi)
  endif()
  # The digests are of the default build's bits; -march=native computes others
  # (docs/performance.md), so there they are not checked.
  if(DEMCRETE_NATIVE AND name MATCHES "^test_digests")
    set_tests_properties(cli.${name} PROPERTIES DISABLED TRUE)
  endif()
endforeach()
