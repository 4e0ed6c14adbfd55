#include "graph/allocator.hpp"

#include <cstdlib>
#include <cstring>

#include <malloc.h>

namespace cubeswarm {

bool keep_freed_memory_for_reuse() {
  const char* mode = std::getenv("CUBESWARM_MALLOC");
  if (mode && std::strcmp(mode, "default") == 0) return false;
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, -1);
  return true;
}

}  // namespace cubeswarm
