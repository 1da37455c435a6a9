#include "bench/engine/memory.hpp"

#include <malloc.h>

namespace seatbench::bench {

void KeepFreedMemory() {
  // blocks below 32 MiB (glibc's largest mmap threshold) from the heap, and a free top of the
  // heap kept up to 1 GiB
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

}  // namespace seatbench::bench
