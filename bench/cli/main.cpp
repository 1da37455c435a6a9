// seatbench: benchmark and controller-comparison harness for semi-active seat
// suspension with an MR damper.
#include "bench/cli/cli.hpp"
#include "bench/engine/memory.hpp"

int main(int argc, char** argv) {
  seatbench::bench::KeepFreedMemory();
  return seatbench::bench::Main(argc, argv);
}
