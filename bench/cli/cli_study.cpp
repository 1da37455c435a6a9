// Options shared by the studies over one configuration (tune, robust).
#include <algorithm>
#include <thread>

#include "bench/cli/cli.hpp"
#include "bench/studies/matrix_file.hpp"

namespace seatbench::bench {

void AddStudyOptions(CLI::App& cmd, StudyOptions& o, const std::string& default_out,
                     const std::string& jobs_doc) {
  o.job.out_dir = default_out;
  o.job.duration_s = 20.0;
  AddParameterOptions(cmd, o.job.preset, o.job.params_files);
  cmd.add_option("--matrix", o.matrix_file, "matrix file whose scenario definitions may be named")
      ->check(CLI::ExistingFile);
  cmd.add_option("--layer", o.layer, "actuation layer: ideal_active, ideal_semiactive, mr, hil")
      ->capture_default_str();
  cmd.add_option("--duration", o.job.duration_s, "simulated seconds per run")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--seed", o.job.seed, "base seed every other seed derives from (default: 1, or the file's)")
      ->check(SeedValidator());
  o.job.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  cmd.add_option("--jobs", o.job.jobs, jobs_doc + " (results do not depend on it)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd.add_option("--out", o.job.out_dir, "results folder (replaced atomically when the job completes)")
      ->capture_default_str();
}

}  // namespace seatbench::bench
