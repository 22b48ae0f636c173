cmake_minimum_required(VERSION 3.18)
project(swarmmap VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
# optimise fully in every build type we use; keep asserts (no -DNDEBUG) in RelWithDebInfo
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g")

option(SWARM_BUILD_TESTS "Build the tests" ON)
option(SWARM_SANITIZE "Build with ASan and UBSan" OFF)
option(SWARM_FUZZ "Build the fuzz targets with libFuzzer (clang)" OFF)
set(SWARM_FUZZ_SECONDS 10 CACHE STRING "How long ctest runs each libFuzzer target")
option(SWARM_WARNINGS_AS_ERRORS "Treat warnings as errors" OFF)

add_compile_options(-Wall -Wextra)
if(SWARM_WARNINGS_AS_ERRORS)
  add_compile_options(-Werror)
endif()
if(SWARM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# Profile-guided optimisation with link-time optimisation (scripts/build --pgo runs both stages:
# "generate" builds instrumented binaries, scripts/pgo-train runs them, "use" builds with the
# profile). Neither changes a result: no flag here reorders floating-point operations.
set(SWARM_PGO "off" CACHE STRING "Profile-guided optimisation: off, generate or use")
set_property(CACHE SWARM_PGO PROPERTY STRINGS off generate use)
set(SWARM_PGO_DIR "${CMAKE_BINARY_DIR}/pgo-profile" CACHE PATH "Where the PGO profile is kept")
if(SWARM_PGO STREQUAL "generate")
  add_compile_options(-fprofile-generate=${SWARM_PGO_DIR} -fprofile-update=prefer-atomic)
  add_link_options(-fprofile-generate=${SWARM_PGO_DIR})
elseif(SWARM_PGO STREQUAL "use")
  # (partial training: what the workload never ran is optimised as without a profile)
  add_compile_options(-fprofile-use=${SWARM_PGO_DIR} -fprofile-partial-training -Wno-missing-profile)
elseif(NOT SWARM_PGO STREQUAL "off")
  message(FATAL_ERROR "SWARM_PGO must be off, generate or use, not '${SWARM_PGO}'")
endif()
if(NOT SWARM_PGO STREQUAL "off")
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
endif()
if(SWARM_FUZZ)
  # coverage for libFuzzer in every library the targets reach
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(PkgConfig REQUIRED)
# double-precision Bullet: the engine's state is double, so contacts need no conversion
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)
# Debian's cpp-httplib is a compiled library: link it and use its -D flags (class layouts)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)  # the store deflates recorded maps
# an MCAP recording's chunks (libzstd-dev, liblz4-dev)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(CycloneDDS REQUIRED)  # with idlc_generate() (needs cyclonedds-tools)
find_package(pagmo REQUIRED)  # CMA-ES and xNES (libpagmo-dev; pulls Boost and Eigen)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # the cooperative localisation's EKF

add_subdirectory(engine)
add_subdirectory(server)

if(SWARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
