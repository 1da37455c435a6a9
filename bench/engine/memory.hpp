#pragma once
// A run's logged signals are a few MB (16-24 vectors of one double per control period), freed
// when its metrics are computed. glibc's malloc gives such blocks back to the kernel at once
// (mmap, or trimming the heap's top), so the next run takes a page fault for each 4 KiB it
// writes: about a tenth of a batched run's time on this machine (perf). KeepFreedMemory()
// raises both thresholds (mallopt), so freed blocks stay with the process for the next runs;
// the process holds at most what its largest moment needed. Programs call it first (the
// seatbench command, seatbench_micro); a library does not (the Python module leaves Python's
// allocator settings alone).
namespace seatbench::bench {

void KeepFreedMemory();

}  // namespace seatbench::bench
