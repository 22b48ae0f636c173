# Everything with I/O lives here: one module per folder, each a library.

# swarm_module(TARGET FOLDER): FOLDER's headers are TARGET's public ones, and only they: its
# include root holds FOLDER alone (a link to it), so a target that does not link TARGET (or a
# library that links it publicly) cannot include "FOLDER/x.h". docs/layout.md draws the arrows.
function(swarm_module target folder)
  set(root ${PROJECT_BINARY_DIR}/modules/${folder})
  if(NOT EXISTS ${root}/${folder})
    file(MAKE_DIRECTORY ${root})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${folder} ${root}/${folder} SYMBOLIC)
  endif()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${target} INTERFACE ${root})
  else()
    target_include_directories(${target} PUBLIC ${root})
  endif()
endfunction()

# codec/: the little-endian byte strings the store's records and the MPI wire share
add_library(swarm_codec INTERFACE)
swarm_module(swarm_codec codec)
target_link_libraries(swarm_codec INTERFACE swarm_evo)

# swarm_embed(OUT FUNC GLOB): generates OUT defining FUNC() from the JSON files matching GLOB
function(swarm_embed out func pattern)
  file(GLOB files CONFIGURE_DEPENDS ${pattern})
  list(SORT files)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} "-DOUT=${out}" "-DFUNC=${func}" "-DFILES=${files}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/config/embed_files.cmake
    DEPENDS ${files} ${CMAKE_CURRENT_SOURCE_DIR}/config/embed_files.cmake
    COMMENT "Embedding ${func}"
    VERBATIM)
endfunction()
swarm_embed(${CMAKE_CURRENT_BINARY_DIR}/embedded_arenas.cc builtin_arena_files
            ${PROJECT_SOURCE_DIR}/configs/arenas/*.json)
swarm_embed(${CMAKE_CURRENT_BINARY_DIR}/embedded_jobs.cc builtin_job_files
            ${PROJECT_SOURCE_DIR}/configs/jobs/*.json)
swarm_embed(${CMAKE_CURRENT_BINARY_DIR}/embedded_suites.cc builtin_suite_files
            ${PROJECT_SOURCE_DIR}/configs/suites/*.json)
swarm_embed(${CMAKE_CURRENT_BINARY_DIR}/embedded_genomes.cc builtin_genome_files
            ${PROJECT_SOURCE_DIR}/configs/genomes/*.json)
swarm_embed(${CMAKE_CURRENT_BINARY_DIR}/embedded_openapi.cc builtin_openapi_files
            ${PROJECT_SOURCE_DIR}/docs/openapi.json)
swarm_embed(${CMAKE_CURRENT_BINARY_DIR}/embedded_schemas.cc builtin_schema_files
            ${PROJECT_SOURCE_DIR}/docs/schemas/*.json)

add_library(swarm_config STATIC
  config/archive_json.cc
  config/arena_json.cc
  config/arena_set_json.cc
  config/connectivity_json.cc
  config/contract_files.cc
  config/document_file.cc
  config/field.cc
  config/genome_json.cc
  config/job_entries.cc
  config/job_json.cc
  config/job_table.cc
  config/json_reader.cc
  config/localisation_json.cc
  config/map_json.cc
  config/replay_json.cc
  config/replay_table.cc
  config/robot_model_json.cc
  config/server_json.cc
  config/suite_json.cc
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_arenas.cc
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_jobs.cc
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_suites.cc
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_genomes.cc
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_openapi.cc
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_schemas.cc
)
swarm_module(swarm_config config)
target_link_libraries(swarm_config PUBLIC swarm_evo nlohmann_json::nlohmann_json)

# mcap/: runs recorded as MCAP files of ROS 2 messages (the writer, CDR, the message types, the
# recorder)
add_library(swarm_mcap STATIC
  mcap/mcap_writer.cc
  mcap/ros2_messages.cc
  mcap/run_recorder.cc
)
swarm_module(swarm_mcap mcap)
target_link_libraries(swarm_mcap PUBLIC swarm_sim PRIVATE swarm_codec ZLIB::ZLIB PkgConfig::ZSTD
                                         PkgConfig::LZ4)

add_library(swarm_jobs STATIC
  jobs/benchmark_report.cc
  jobs/generation_loop.cc
  jobs/results.cc
  jobs/thread_pool_evaluator.cc
)
swarm_module(swarm_jobs jobs)
target_link_libraries(swarm_jobs PUBLIC swarm_evo nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE swarm_mcap)

# metrics/: the metrics registry and the one writer of the Prometheus text format
add_library(swarm_metrics STATIC metrics/registry.cc)
swarm_module(swarm_metrics metrics)
target_link_libraries(swarm_metrics PRIVATE swarm_sim)  # (swarm/base.h)

# mpi/: the MPI evaluator. Its message format needs no MPI, so that it is built and tested in
# every build; the session, rank 0's coordinator and the worker loop need Open MPI (Debian's
# libopenmpi-dev), for --evaluator mpi: optional at build time
add_library(swarm_mpi STATIC mpi/wire.cc)
swarm_module(swarm_mpi mpi)
target_link_libraries(swarm_mpi PUBLIC swarm_evo swarm_metrics PRIVATE swarm_codec)
find_package(MPI COMPONENTS C)
if(MPI_C_FOUND)
  message(STATUS "MPI found: ${MPI_C_LIBRARIES} (--evaluator mpi)")
  target_sources(swarm_mpi PRIVATE mpi/coordinator.cc mpi/session.cc mpi/worker.cc)
  target_link_libraries(swarm_mpi PUBLIC swarm_jobs swarm_config MPI::MPI_C)
  # the C API only (mpi.h pulls in the deprecated C++ bindings otherwise)
  target_compile_definitions(swarm_mpi PUBLIC SWARM_HAVE_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
else()
  message(STATUS "MPI not found: --evaluator mpi will say so (install libopenmpi-dev)")
endif()

find_package(PNG REQUIRED)
# OSMesa: off-screen GL on the CPU (llvmpipe). Link libOSMesa only, never libGL as well.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
add_library(swarm_render STATIC
  render/benchmark_charts.cc
  render/gl_renderer.cc
  render/image.cc
  render/map_png.cc
  render/map_raster.cc
  render/map_scene.cc
  render/render_service.cc
  render/stroke_font.cc
)
swarm_module(swarm_render render)
target_link_libraries(swarm_render PUBLIC swarm_evo nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE PNG::PNG PkgConfig::OSMESA)

# enki/: Enki (Debian's libenki-dev) as a second physics and the bench workload in it, for the
# CLI's replay, benchmark and bench: optional at build time (linked privately)
add_library(swarm_enki STATIC enki/enki_trial.cc enki/enki_workload.cc enki/enki_world.cc)
swarm_module(swarm_enki enki)
target_link_libraries(swarm_enki PUBLIC swarm_evo)
find_path(ENKI_INCLUDE_DIR enki/PhysicalEngine.h)
find_library(ENKI_LIBRARY enki)
if(ENKI_INCLUDE_DIR AND ENKI_LIBRARY)
  message(STATUS "Enki found: ${ENKI_LIBRARY} (bench --compare enki)")
  target_compile_definitions(swarm_enki PUBLIC SWARM_HAVE_ENKI)
  target_include_directories(swarm_enki PRIVATE ${ENKI_INCLUDE_DIR})
  target_link_libraries(swarm_enki PRIVATE ${ENKI_LIBRARY})
else()
  message(STATUS "Enki not found: bench --compare enki will say so (install libenki-dev)")
endif()

# cli/: the commands of `swarmmap`
# export/: genomes as code for real robots (the e-puck2's main processor)
add_library(swarm_export STATIC export/epuck2_export.cc export/epuck2_layer.cc)
swarm_module(swarm_export export)
target_link_libraries(swarm_export PUBLIC swarm_config)

add_library(swarm_cli_lib STATIC
  cli/bench.cc
  cli/calibrate.cc
  cli/diverge.cc
  cli/evolve.cc
  cli/archive.cc
  cli/export.cc
  cli/http_load.cc
  cli/map_picture.cc
  cli/replay.cc
  cli/schema.cc
  cli/benchmark.cc
  cli/render.cc
  cli/simulate.cc
  cli/sub.cc
  cli/trajectory_diff.cc
  cli/validate.cc
)
swarm_module(swarm_cli_lib cli)
target_link_libraries(swarm_cli_lib PUBLIC swarm_app swarm_enki swarm_config swarm_jobs
                      swarm_render swarm_dds swarm_export swarm_mcap)

add_executable(swarmmap app/swarmmap.cc)
target_link_libraries(swarmmap PRIVATE swarm_cli_lib)
set_target_properties(swarmmap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

add_library(swarm_store STATIC
  store/backup.cc
  store/job_state.cc
  store/ledger.cc
  store/record_checksum.cc
  store/replay_run_codec.cc
  store/jobs_table.cc
  store/replays_table.cc
  store/schema.cc
  store/store.cc
  store/trial_record_codec.cc
)
swarm_module(swarm_store store)
target_link_libraries(swarm_store PUBLIC swarm_evo PRIVATE swarm_codec SQLite::SQLite3 ZLIB::ZLIB
                                          nlohmann_json::nlohmann_json)

# DDS (Cyclone DDS, C API): types generated from idl/ at build time; the generated C is compiled
# into this library only (linked privately), the rest of the code sees plain C++ headers
idlc_generate(TARGET swarm_idl
  FILES ${PROJECT_SOURCE_DIR}/idl/swarmmap.idl ${PROJECT_SOURCE_DIR}/idl/ros2_types.idl
  WARNINGS no-implicit-extensibility)
add_library(swarm_dds STATIC
  dds/best_map.cc
  dds/participant.cc
  dds/publisher.cc
  dds/subscriber.cc
)
swarm_module(swarm_dds dds)
target_link_libraries(swarm_dds PUBLIC swarm_evo CycloneDDS::ddsc nlohmann_json::nlohmann_json
                      PRIVATE swarm_idl)

# service/: the server's queues of jobs and replays on the store, its events and its log
add_library(swarm_service STATIC
  service/job_manager.cc
  service/log.cc
  service/replay_runner.cc
  service/work_queue.cc
)
swarm_module(swarm_service service)
target_link_libraries(swarm_service PUBLIC swarm_store swarm_jobs swarm_config PRIVATE swarm_mcap)

add_library(swarm_api STATIC
  api/api_server.cc
  api/auth.cc
  api/contract_routes.cc
  api/errors.cc
  api/event_routes.cc
  api/guarded_server.cc
  api/image_routes.cc
  api/job_routes.cc
  api/replay_routes.cc
  api/http_metrics.cc
  api/request_guard.cc
  api/resources.cc
  api/static_files.cc
)
swarm_module(swarm_api api)
target_link_libraries(swarm_api PUBLIC swarm_service swarm_dds swarm_render swarm_metrics
                      PRIVATE PkgConfig::HTTPLIB)

# app/: the flags and the MPI run both binaries share, and the DDS side of swarmmapd (the job and
# replay events to the publisher); swarmmap.cc and swarmmapd.cc, the two binaries' wiring
add_library(swarm_app STATIC app/args.cc app/dds_bridge.cc app/mpi_run.cc)
swarm_module(swarm_app app)
target_link_libraries(swarm_app PUBLIC swarm_config swarm_jobs swarm_mpi swarm_dds swarm_service)

# (not the CLI's library: swarmmapd has no Enki and no HTTP load tool)
add_executable(swarmmapd app/swarmmapd.cc)
target_link_libraries(swarmmapd PRIVATE swarm_api swarm_app)
set_target_properties(swarmmapd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
