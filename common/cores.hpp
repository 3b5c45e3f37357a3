#pragma once
// How many threads a run should take. OpenMP threads beyond the cores that are idle only wait
// (spinning, and stealing time from the work already there), so a run that is not told how many
// threads to use takes the idle ones. Results do not depend on it: the engine is bit-identical
// for any thread count.
#include <algorithm>
#include <atomic>
#include <optional>

namespace gbmlab {

// cores minus the machine's 1-minute load average (rounded), within [1, cores]; cores when the
// load cannot be read.
int idle_cores(int cores);

// Jobs that share a machine's cores (ensemble/runner.cpp): each starts with `base` threads, and a
// worker that finds no job left gives its threads to the jobs still running, so an ensemble's
// last jobs do not leave cores idle. The threads in use never exceed the workers' at the start.
struct CoreShare {
  int base = 1;
  std::atomic<int> freed{0};    // threads of the workers that have finished
  std::atomic<int> running{0};  // jobs running
  int threads() const { return base + freed.load() / std::max(1, running.load()); }
};

// The share the calling thread's jobs run under (the runner sets it on its workers; null: none).
void set_core_share(const CoreShare* share);
// The threads the calling thread's job may use now, or nullopt outside a share. A long job (a lab
// test, once per record) sets OpenMP's count to it between parallel regions.
std::optional<int> share_threads();

}  // namespace gbmlab
