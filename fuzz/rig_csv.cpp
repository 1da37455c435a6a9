// A rig CSV file for `seatbench identify` (damper/rig_data.hpp): default columns with the
// Savitzky–Golay derivatives, and a constant voltage with bad rows skipped.
#include <sstream>

#include "damper/rig_data.hpp"
#include "fuzz/fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace dm = seatbench::damper;
  const std::string text = seatbench::fuzz::Text(data, size);
  dm::RigCsvOptions lenient;
  lenient.constant_voltage_v = 1.0;
  lenient.skip_bad_rows = true;
  for (const dm::RigCsvOptions& options : {dm::RigCsvOptions{}, lenient}) {
    seatbench::fuzz::AcceptOrReject([&] {
      std::istringstream in(text);
      dm::ReadRigCsv(in, "fuzz.csv", options);
    });
  }
  return 0;
}
