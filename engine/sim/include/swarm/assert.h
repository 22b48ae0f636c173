// SWARM_ASSERT: a check at the engine's entry points and indices that stays on in every build
// type (RelWithDebInfo and Release too), as Box2D's B2_ASSERT does, so that a caller's mistake
// (a wrong index, sizes that do not match) stops with a message instead of giving a silently
// wrong result. It throws AssertionFailure: the engine does no I/O, and a server can fail the
// one job that hit it and go on.
#pragma once

#include <stdexcept>
#include <string>

namespace swarm {

struct AssertionFailure : std::logic_error {
  using std::logic_error::logic_error;
};

[[noreturn]] inline void assertion_failed(const char* condition, const char* message,
                                          const char* file, int line) {
  throw AssertionFailure(std::string(file) + ":" + std::to_string(line) + ": " + message + " (" +
                         condition + ")");
}

}  // namespace swarm

#define SWARM_ASSERT(condition, message) \
  ((condition) ? static_cast<void>(0)    \
               : ::swarm::assertion_failed(#condition, message, __FILE__, __LINE__))
