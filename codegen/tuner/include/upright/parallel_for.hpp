// One loop over independent items on every core (OpenMP), for the tuner's
// evaluations and the verification runs. Each item writes only its own
// result, so the outcome is the same whatever the cores and the schedule.
#pragma once

#include <cstddef>
#include <exception>
#include <vector>

namespace upright {

// body(i) for every i in [0, n), `chunk` items at a time per core. An
// exception may not leave an OpenMP loop: each is kept, and the one of the
// lowest index is rethrown once every item has run.
template <class Body>
void parallel_for(std::size_t n, int chunk, const Body& body) {
  std::vector<std::exception_ptr> failures(n);
#pragma omp parallel for schedule(dynamic, chunk)
  for (std::size_t i = 0; i < n; ++i) {
    try {
      body(i);
    } catch (...) {
      failures[i] = std::current_exception();
    }
  }
  for (const std::exception_ptr& f : failures)
    if (f) std::rethrow_exception(f);
}

}  // namespace upright
