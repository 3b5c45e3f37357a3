#pragma once
// How many threads a run should take. OpenMP threads beyond the cores that are idle only wait
// (spinning, and stealing time from the work already there), so a run that is not told how many
// threads to use takes the idle ones. Results do not depend on it: the engine is bit-identical
// for any thread count.

namespace gbmlab {

// cores minus the machine's 1-minute load average (rounded), within [1, cores]; cores when the
// load cannot be read.
int idle_cores(int cores);

}  // namespace gbmlab
