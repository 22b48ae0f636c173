// Writes that wait for the storage: a full disk (or quota) or an I/O error is not a reason to
// fail a job or to crash; what was to be written is still in memory, so the write is retried
// until the storage takes it or the caller stops waiting.
#pragma once

#include <string>

#include "store/store.h"

namespace swarm::service {

// Runs write(); while it throws a StoreError whose storage is unavailable, calls
// wait(reason, first) (false = stop waiting) and runs it again. Other errors propagate.
// True when the write happened.
template <class Write, class Wait>
bool write_or_wait(Write&& write, Wait&& wait) {
  for (bool first = true;; first = false) {
    try {
      write();
      return true;
    } catch (const store::StoreError& e) {
      if (!e.storage_unavailable()) throw;
      if (!wait(std::string(e.what()), first)) return false;
    }
  }
}

}  // namespace swarm::service
