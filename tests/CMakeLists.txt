find_package(GTest REQUIRED)
include(GoogleTest)

# swarm_test(name SOURCES...): one gtest executable per source family, discovered by ctest.
function(swarm_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE swarm_cli_lib GTest::gtest_main Threads::Threads)
  target_compile_definitions(${name} PRIVATE
    SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SWARM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp")
endfunction()

swarm_test(engine_tests
  engine/sim/arena_test.cc
  engine/sim/assert_test.cc
  engine/sim/bullet_world_test.cc
  engine/sim/connectivity_layer_test.cc
  engine/sim/controller_test.cc
  engine/sim/determinism_test.cc
  engine/sim/differential_drive_test.cc
  engine/sim/epuck_test.cc
  engine/sim/field_metrics_test.cc
  engine/sim/frontier_test.cc
  engine/sim/geometry_test.cc
  engine/sim/map_inputs_test.cc
  engine/sim/map_metrics_test.cc
  engine/sim/mapper_test.cc
  engine/sim/localisation_test.cc
  engine/sim/odometry_test.cc
  engine/sim/placement_test.cc
  engine/sim/map_lanes_test.cc
  engine/sim/ray_lanes_test.cc
  engine/sim/ray_caster_test.cc
  engine/sim/rng_test.cc
  engine/sim/rooms_test.cc
  engine/sim/simulation_test.cc
  engine/sim/uniform_grid_test.cc
  engine/evo/benchmark_test.cc
  engine/evo/evaluation_test.cc
  engine/evo/evolution_test.cc
  engine/evo/fitness_test.cc
  engine/evo/generation_result_test.cc
  engine/evo/genetic_algorithm_test.cc
  engine/evo/map_elites_test.cc
  engine/evo/neural_network_test.cc
  engine/evo/optimizer_test.cc
  engine/evo/randomisation_test.cc
  engine/evo/statistics_test.cc
  engine/evo/validation_test.cc
)
# (the libraries' src/ too: internal headers such as ray_lanes.h and bullet_world.h are tested
# directly)
target_include_directories(engine_tests PRIVATE engine ${PROJECT_SOURCE_DIR}/engine/sim/src
                           ${PROJECT_SOURCE_DIR}/engine/evo/src ${PROJECT_SOURCE_DIR}/engine/internal)

# README.md and docs/: no dead relative link, a README of at most 200 lines
swarm_test(docs_tests docs/layout_test.cc docs/links_test.cc)

swarm_test(server_tests
  server/arena_json_test.cc
  server/benchmark_report_test.cc
  server/cli_engines_test.cc
  server/archive_cli_test.cc
  server/cli_test.cc
  server/job_json_test.cc
  server/job_table_test.cc
  server/localisation_json_test.cc
  server/mcap_writer_test.cc
  server/run_recorder_test.cc
  server/epuck2_export_test.cc
  server/replay_json_test.cc
  server/robot_model_test.cc
  server/suite_json_test.cc
  server/shipped_genomes_test.cc
  server/json_reader_test.cc
  server/render_test.cc
  server/server_json_test.cc
  server/thread_pool_evaluator_test.cc
  server/trajectory_diff_test.cc
  server/transport_rule_test.cc
)
find_package(PNG REQUIRED)
target_link_libraries(server_tests PRIVATE PNG::PNG ZLIB::ZLIB PkgConfig::ZSTD PkgConfig::LZ4)
add_dependencies(server_tests swarmmap)

# swarmmapd: the store, the API in process, and the daemon as a process (kill and recover)
swarm_test(service_tests
  server/api_damaged_records_test.cc
  server/api_events_test.cc
  server/api_images_test.cc
  server/api_jobs_test.cc
  server/api_replays_test.cc
  server/api_service_test.cc
  server/daemon_test.cc
  server/dds_test.cc
  server/guarded_server_test.cc
  server/log_test.cc
  server/metrics_registry_test.cc
  server/static_files_test.cc
  server/store_test.cc
  server/replay_run_codec_test.cc
  server/shared_cache_test.cc
  server/stored_records_test.cc
  server/trial_record_codec_test.cc
  server/work_queue_test.cc
)
target_link_libraries(service_tests PRIVATE swarm_api SQLite::SQLite3 PkgConfig::HTTPLIB PNG::PNG)
add_dependencies(service_tests swarmmap swarmmapd)

# --evaluator mpi: the message format, and the binaries under mpirun (where it is installed)
swarm_test(mpi_tests server/mpi_test.cc)
target_link_libraries(mpi_tests PRIVATE PkgConfig::HTTPLIB)
add_dependencies(mpi_tests swarmmap swarmmapd)

# micro-benchmarks (Google Benchmark): built with the tests, smoke-run by ctest so they keep working
find_package(benchmark REQUIRED)
add_executable(engine_bench bench/engine_bench.cc)
target_link_libraries(engine_bench PRIVATE swarm_config benchmark::benchmark)
target_include_directories(engine_bench PRIVATE ${PROJECT_SOURCE_DIR}/engine/sim/src)  # BulletWorld
add_test(NAME engine_bench_smoke
         COMMAND engine_bench --benchmark_min_time=0.001 --benchmark_filter=robots:4)
set_tests_properties(engine_bench_smoke PROPERTIES LABELS bench)
add_executable(service_bench bench/service_bench.cc)
target_link_libraries(service_bench PRIVATE swarm_store swarm_dds swarm_jobs swarm_config
                      swarm_render benchmark::benchmark)
add_test(NAME service_bench_smoke COMMAND service_bench --benchmark_min_time=0.001)
set_tests_properties(service_bench_smoke PROPERTIES LABELS bench)

# the dashboard in a real browser (Debian's chromium, playwright-core from npm: scripts/test
# installs both); screenshots go to build/screenshots/
find_program(NODE_EXECUTABLE node REQUIRED)
# fuzz targets, one per parser and one for HTTP request handling (tests/fuzz). With
# SWARM_FUZZ (clang: scripts/test --sanitize) they are libFuzzer binaries that ctest runs for
# 10 s each from the committed seed corpus (new inputs go to the build directory); otherwise a
# driver of our own runs each once on every seed, as a regression test.
set(SWARM_FUZZERS job arena replay genome server_config http)
foreach(name ${SWARM_FUZZERS})
  if(SWARM_FUZZ)
    add_executable(fuzz_${name} fuzz/fuzz_${name}.cc)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set(found ${CMAKE_CURRENT_BINARY_DIR}/fuzz_corpus/${name})
    file(MAKE_DIRECTORY ${found})
    add_test(NAME fuzz_${name}
             COMMAND fuzz_${name} -max_total_time=${SWARM_FUZZ_SECONDS} -timeout=25
                     -rss_limit_mb=4096 -print_final_stats=1 ${found}
                     ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${name})
    set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  else()
    add_executable(fuzz_${name} fuzz/fuzz_${name}.cc fuzz/corpus_main.cc)
    add_test(NAME fuzz_${name}_corpus
             COMMAND fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${name})
    set_tests_properties(fuzz_${name}_corpus PROPERTIES LABELS fuzz)
  endif()
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
  if(name STREQUAL "http")
    target_link_libraries(fuzz_${name} PRIVATE swarm_api)
  else()
    target_link_libraries(fuzz_${name} PRIVATE swarm_config)
  endif()
endforeach()

# the curl + jq API suite (tests/api/run.sh, also for checking a deployment) against a server
# without and one with a token
add_test(NAME api_suite COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/api/ctest.sh
         $<TARGET_FILE:swarmmapd> ${PROJECT_SOURCE_DIR}/web ${NODE_EXECUTABLE})
set_tests_properties(api_suite PROPERTIES TIMEOUT 600 LABELS api)
# the README's five-minute tour, every command line of it in order (curl and build/swarmmap),
# against a swarmmapd with DDS on, from a folder of the reader's own
add_test(NAME readme_tour COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/api/tour.sh
         ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}/README.md)
set_tests_properties(readme_tour PROPERTIES TIMEOUT 900 LABELS api)

# the machine-readable contracts (npm packages in tests/contracts, installed by scripts/test):
# the OpenAPI document linted by Redocly's strict rules; the JSON Schemas against every shipped
# file and, beside swarmmap validate, the fuzz corpora
add_test(NAME openapi_lint
         COMMAND ${NODE_EXECUTABLE}
                 ${PROJECT_SOURCE_DIR}/tests/contracts/node_modules/@redocly/cli/bin/cli.js lint
                 --extends recommended-strict ${PROJECT_SOURCE_DIR}/docs/openapi.json)
set_tests_properties(openapi_lint PROPERTIES TIMEOUT 120 LABELS contracts
                     ENVIRONMENT "REDOCLY_TELEMETRY=off;REDOCLY_SUPPRESS_UPDATE_NOTICE=true")
add_test(NAME json_schemas
         COMMAND ${NODE_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/contracts/schemas.mjs
                 $<TARGET_FILE:swarmmap>)
set_tests_properties(json_schemas PROPERTIES TIMEOUT 300 LABELS contracts)
# the served schemas against swarmmap validate on random mutants of the shipped job, arena,
# genome, suite and server-config files (fixed seed, 1,000 or more per kind): they agree but for
# the named cross-field rules
add_test(NAME schema_agreement
         COMMAND ${NODE_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/contracts/agreement.mjs
                 $<TARGET_FILE:swarmmap>)
set_tests_properties(schema_agreement PROPERTIES TIMEOUT 300 LABELS contracts)
# the OpenAPI document's request bodies against a swarmmapd of the test's own, on random mutants
# of valid POST /v1/jobs and /v1/replays bodies (fixed seed, 1,000 or more each): the schema and
# the server's 201 or 400 agree but for the named cross-field rules and the server's limits
add_test(NAME request_agreement
         COMMAND ${NODE_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/contracts/requests.mjs
                 $<TARGET_FILE:swarmmapd>)
set_tests_properties(request_agreement PROPERTIES TIMEOUT 300 LABELS contracts)

# MCAP recordings (simulate and replay --mcap) read by Foxglove's own libraries (npm packages in
# tests/mcap, installed by scripts/test; the zstd and lz4 tools decompress the chunks)
add_test(NAME mcap_recordings
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/mcap/recordings.sh $<TARGET_FILE:swarmmap>
                 ${NODE_EXECUTABLE})
set_tests_properties(mcap_recordings PROPERTIES TIMEOUT 600 LABELS mcap)

add_test(NAME dashboard_browser
         COMMAND ${NODE_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/web/dashboard.test.mjs
                 $<TARGET_FILE:swarmmapd> ${PROJECT_SOURCE_DIR}/web ${PROJECT_BINARY_DIR}/screenshots)
set_tests_properties(dashboard_browser PROPERTIES TIMEOUT 600 LABELS browser)

# the e-puck2 export (tests/export): shipped genomes exported at build time by the swarmmap just
# built (explore_map: Elman with R&B and map inputs; report: feed-forward, IR only;
# explore_tether: trained under the tether layer; explore_map_k_nearest: explore_map given the
# k_nearest layer at export). Each module is built natively into a test of its own (the C
# symbols are the same) and cross-compiled for the e-puck2's Cortex-M4F, with its code, stack
# and state sizes reported.
foreach(variant explore_map report explore_tether explore_map:k_nearest)
  string(REPLACE ":" ";" parts ${variant})
  list(GET parts 0 genome)
  set(layer "")
  set(layer_flag "")
  set(name ${genome})
  list(LENGTH parts n)
  if(n GREATER 1)
    list(GET parts 1 layer)
    set(layer_flag --connectivity ${layer})
    set(name ${genome}_${layer})
  endif()
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/epuck2_${name})
  add_custom_command(
    OUTPUT ${dir}/swarm_controller.c ${dir}/swarm_controller.h
    COMMAND $<TARGET_FILE:swarmmap> export ${genome} --target epuck2 ${layer_flag} --out ${dir}
    DEPENDS swarmmap ${PROJECT_SOURCE_DIR}/configs/genomes/${genome}.json
    COMMENT "swarmmap export ${genome} --target epuck2 ${layer_flag}")
  add_library(epuck2_${name} STATIC ${dir}/swarm_controller.c)
  target_include_directories(epuck2_${name} PUBLIC ${dir})
  target_compile_options(epuck2_${name} PRIVATE -std=c99 -Wall -Wextra -Werror -Wpedantic)
  target_link_libraries(epuck2_${name} PUBLIC m)
  swarm_test(epuck2_${name}_tests export/epuck2_module_test.cc)
  target_link_libraries(epuck2_${name}_tests PRIVATE epuck2_${name})
  target_compile_definitions(epuck2_${name}_tests PRIVATE SWARM_EXPORTED_GENOME="${genome}"
                                                          SWARM_EXPORTED_CONNECTIVITY="${layer}")
  add_test(NAME epuck2_${name}_cross_compile
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/export/cross_compile.sh ${dir})
  set_tests_properties(epuck2_${name}_cross_compile PROPERTIES LABELS export)
endforeach()
