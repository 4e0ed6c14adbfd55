#pragma once
// Process-wide allocator set-up. Touching freshly mapped pages is slow on these machines (0.39 GB/s
// against 6.7 GB/s for reused memory), and LibTorch frees and re-allocates its large tensors every
// training step through glibc, so glibc must keep freed memory instead of returning it to the system.

namespace cubeswarm {

/// Unless the environment variable CUBESWARM_MALLOC=default is set: serve large blocks from the heap
/// rather than fresh mmap()s (M_MMAP_MAX = 0) and never trim the heap (M_TRIM_THRESHOLD = -1).
/// Call once at program start, before large allocations. Returns whether it was applied.
bool keep_freed_memory_for_reuse();

}  // namespace cubeswarm
