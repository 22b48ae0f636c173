// A Cyclone DDS participant on the configured domain, and the QoS swarmmap uses (shared by the
// publisher and the `swarmmap sub` tool, so both sides match by construction).
#pragma once

#include <dds/dds.h>

#include <string>

#include "dds/options.h"

namespace swarm::dds {

// The built-in default configuration: configs/cyclonedds-loopback.xml.
extern const char* const kLoopbackConfig;

// A participant on options.config_uri, else $CYCLONEDDS_URI, else kLoopbackConfig; or a
// negative entity with `error` set.
dds_entity_t create_participant(const DdsOptions& options, std::string& error);

// Maps and progress: reliable, transient-local, keep-last 1 (a late subscriber gets the current
// state, as nav2's map_server does for /map). XCDR1, as ROS 2 readers require.
dds_qos_t* latched_qos();
// Poses: reliable, volatile, keep-last 16 (a slow reader loses old poses, never blocks a replay).
dds_qos_t* stream_qos();

}  // namespace swarm::dds
