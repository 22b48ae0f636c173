# Everything with I/O lives here. For now: config parsing and the `swarmmap` CLI.
file(GLOB SWARM_ARENA_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/arenas/*.json)
list(SORT SWARM_ARENA_FILES)
set(SWARM_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/embedded_arenas.cc)
add_custom_command(
  OUTPUT ${SWARM_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} "-DOUT=${SWARM_EMBEDDED}" "-DFILES=${SWARM_ARENA_FILES}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/config/embed_files.cmake
  DEPENDS ${SWARM_ARENA_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/config/embed_files.cmake
  COMMENT "Embedding configs/arenas"
  VERBATIM)

add_library(swarm_config STATIC
  config/arena_json.cc
  config/json_reader.cc
  ${SWARM_EMBEDDED}
)
target_include_directories(swarm_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_config PUBLIC swarm_engine nlohmann_json::nlohmann_json)

add_library(swarm_jobs STATIC
  jobs/thread_pool_evaluator.cc
)
target_include_directories(swarm_jobs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_jobs PUBLIC swarm_engine Threads::Threads)

add_library(swarm_cli_lib STATIC
  cli/args.cc
  cli/bench.cc
  cli/simulate.cc
)
target_include_directories(swarm_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_cli_lib PUBLIC swarm_config swarm_jobs)

add_executable(swarmmap cli/main.cc)
target_link_libraries(swarmmap PRIVATE swarm_cli_lib)
set_target_properties(swarmmap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
