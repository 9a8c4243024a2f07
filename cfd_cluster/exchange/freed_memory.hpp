#pragma once
// A process setting of the programs of a coupled run (the solver ranks, the
// bridge, the coupling bench's stand-in): they allocate and free buffers of
// a few hundred kB every exchange, which glibc would otherwise map and unmap
// each time (page faults and TLB flushes). Called first thing in main().
// What it saved: docs/cfd_bridge.md, "CPU seconds over a coupled run".

#include <malloc.h>

namespace pilcfd::cfd {

// Keeps freed memory in the process: allocations below 64 MB come from the
// heap, and the heap is not trimmed back below 512 MB.
inline void hold_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

}  // namespace pilcfd::cfd
