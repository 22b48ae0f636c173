# The simulation and evolution core: no I/O, no JSON, no threads. Two libraries, each with its
# public headers in include/swarm/ and its internals in src/ (as MuJoCo and Box2D keep theirs).
# Bit-identical results need the same arithmetic: no fused multiply-add contraction in either.

# internal/: header-only helpers both libraries use privately (integer rounding)
add_library(swarm_engine_internal INTERFACE)
target_include_directories(swarm_engine_internal INTERFACE internal)

# sim/: the world, the robots, their sensors, localisation, the shared mapper and the metrics.
# Bullet and Eigen private.
add_library(swarm_sim STATIC
  sim/src/arena.cc
  sim/src/box_index.cc
  sim/src/bullet_world.cc
  sim/src/connectivity_layer.cc
  sim/src/controller.cc
  sim/src/differential_drive.cc
  sim/src/epuck.cc
  sim/src/field_metrics.cc
  sim/src/floor_layouts.cc
  sim/src/frontier.cc
  sim/src/geometry.cc
  sim/src/localisation.cc
  sim/src/map_inputs.cc
  sim/src/map_lanes.cc
  sim/src/map_metrics.cc
  sim/src/mapper.cc
  sim/src/occupancy_grid.cc
  sim/src/odometry.cc
  sim/src/placement.cc
  sim/src/ray_caster.cc
  sim/src/ray_lanes.cc
  sim/src/rng.cc
  sim/src/rooms.cc
  sim/src/simulation.cc
  sim/src/trajectory.cc
  sim/src/uniform_grid.cc
)
# the AVX2 kernels (IR casting, the mapper's rays): one file built with -mavx2 (no FMA: the same
# rounding), chosen at run time where the CPU has AVX2; every x86-64 runs the SSE2 ones, other
# CPUs the scalar ones
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(swarm_sim PRIVATE sim/src/lanes_avx2.cc)
  set_source_files_properties(sim/src/lanes_avx2.cc PROPERTIES COMPILE_OPTIONS "-mavx2")
  target_compile_definitions(swarm_sim PRIVATE SWARM_AVX2_KERNELS)
endif()
target_include_directories(swarm_sim PUBLIC sim/include PRIVATE sim/src)
target_link_libraries(swarm_sim PRIVATE PkgConfig::BULLET Eigen3::Eigen swarm_engine_internal)
target_compile_options(swarm_sim PRIVATE -ffp-contract=off)

# evo/: the networks, the optimisers, fitness, trial evaluation, evolution and the held-out
# benchmark. pagmo private.
add_library(swarm_evo STATIC
  evo/src/archive.cc
  evo/src/benchmark.cc
  evo/src/evaluation.cc
  evo/src/evolution.cc
  evo/src/fitness.cc
  evo/src/generation_result.cc
  evo/src/validation.cc
  evo/src/genetic_algorithm.cc
  evo/src/map_elites.cc
  evo/src/neural_network.cc
  evo/src/optimizer.cc
  evo/src/pagmo_optimizer.cc
  evo/src/pareto.cc
  evo/src/statistics.cc
)
target_include_directories(swarm_evo PUBLIC evo/include PRIVATE evo/src)
target_link_libraries(swarm_evo PUBLIC swarm_sim PRIVATE Pagmo::pagmo swarm_engine_internal)
target_compile_options(swarm_evo PRIVATE -ffp-contract=off)
