#include "store/job_state.h"

namespace swarm::store {

const char* state_name(JobState s) {
  switch (s) {
    case JobState::kQueued:
      return "QUEUED";
    case JobState::kRunning:
      return "RUNNING";
    case JobState::kPaused:
      return "PAUSED";
    case JobState::kSucceeded:
      return "SUCCEEDED";
    case JobState::kFailed:
      return "FAILED";
    case JobState::kCancelled:
      return "CANCELLED";
  }
  return "?";
}

std::optional<JobState> parse_state(const std::string& name) {
  for (JobState s : {JobState::kQueued, JobState::kRunning, JobState::kPaused, JobState::kSucceeded,
                     JobState::kFailed, JobState::kCancelled})
    if (name == state_name(s)) return s;
  return std::nullopt;
}

bool is_terminal(JobState s) {
  return s == JobState::kSucceeded || s == JobState::kFailed || s == JobState::kCancelled;
}

std::optional<JobState> apply(JobAction action, JobState from) {
  switch (action) {
    case JobAction::kCancel:
      if (!is_terminal(from)) return JobState::kCancelled;
      break;
    case JobAction::kPause:
      if (from == JobState::kQueued || from == JobState::kRunning) return JobState::kPaused;
      break;
    case JobAction::kResume:
      if (from == JobState::kPaused) return JobState::kQueued;
      break;
  }
  return std::nullopt;
}

}  // namespace swarm::store
