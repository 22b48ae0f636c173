# The simulation core: no I/O, no JSON, no threads. Bullet stays private.
add_library(swarm_engine STATIC
  src/arena.cc
  src/benchmark.cc
  src/box_index.cc
  src/bullet_world.cc
  src/controller.cc
  src/differential_drive.cc
  src/epuck.cc
  src/evaluation.cc
  src/evolution.cc
  src/field_metrics.cc
  src/fitness.cc
  src/generation_result.cc
  src/frontier.cc
  src/genetic_algorithm.cc
  src/geometry.cc
  src/map_inputs.cc
  src/map_metrics.cc
  src/mapper.cc
  src/occupancy_grid.cc
  src/optimizer.cc
  src/pagmo_optimizer.cc
  src/pareto.cc
  src/placement.cc
  src/neural_network.cc
  src/ray_caster.cc
  src/rng.cc
  src/floor_layouts.cc
  src/rooms.cc
  src/simulation.cc
  src/statistics.cc
  src/trajectory.cc
  src/uniform_grid.cc
)
target_include_directories(swarm_engine PUBLIC include)
target_link_libraries(swarm_engine PRIVATE PkgConfig::BULLET Pagmo::pagmo)
# bit-identical results need the same arithmetic: no fused multiply-add contraction
target_compile_options(swarm_engine PRIVATE -ffp-contract=off)
