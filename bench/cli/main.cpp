// seatbench: benchmark and controller-comparison harness for semi-active seat
// suspension with an MR damper.
#include "bench/cli/cli.hpp"

int main(int argc, char** argv) { return seatbench::bench::Main(argc, argv); }
