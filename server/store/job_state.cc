#include "store/job_state.h"

#include "swarm/base.h"

namespace swarm::store {

namespace {
constexpr EnumName<JobState> kStateNames[] = {
    {JobState::kQueued, "QUEUED"}, {JobState::kRunning, "RUNNING"},
    {JobState::kPaused, "PAUSED"}, {JobState::kSucceeded, "SUCCEEDED"},
    {JobState::kFailed, "FAILED"}, {JobState::kCancelled, "CANCELLED"}};
}  // namespace

const char* state_name(JobState s) {
  return name_of(kStateNames, s);
}

std::optional<JobState> parse_state(const std::string& name) {
  JobState s;
  if (!value_of(kStateNames, name, s)) return std::nullopt;
  return s;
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
