// The life cycle of a job (and of a replay), with the legal transitions.
//
//   QUEUED --start--> RUNNING --finish--> SUCCEEDED | FAILED
//   QUEUED | RUNNING --pause--> PAUSED --resume--> QUEUED
//   QUEUED | RUNNING | PAUSED --cancel--> CANCELLED
#pragma once

#include <optional>
#include <string>

namespace swarm::store {

enum class JobState { kQueued, kRunning, kPaused, kSucceeded, kFailed, kCancelled };

const char* state_name(JobState s);  // "QUEUED", ...
std::optional<JobState> parse_state(const std::string& name);
bool is_terminal(JobState s);  // SUCCEEDED, FAILED, CANCELLED

enum class JobAction { kCancel, kPause, kResume };
// The state an action leads to, or nothing when it is illegal from `from`.
std::optional<JobState> apply(JobAction action, JobState from);

}  // namespace swarm::store
