find_package(GTest REQUIRED)
include(GoogleTest)

# swarm_test(name SOURCES...): one gtest executable per source family, discovered by ctest.
function(swarm_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE swarm_cli_lib GTest::gtest_main Threads::Threads)
  target_compile_definitions(${name} PRIVATE
    SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SWARM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()
