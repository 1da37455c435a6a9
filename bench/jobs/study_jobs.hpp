#pragma once
// The studies over one configuration, whole: `seatbench tune` (every law's gains by the same
// swarm and budget, judged on held-out roads), `seatbench robust` (Monte Carlo over the plant
// and damper) and `seatbench calibrate` (the bounded search for the paper's figures), each
// printing its tables and writing its results folder.
#include <string>
#include <vector>

#include "bench/jobs/job.hpp"
#include "bench/studies/calibration.hpp"
#include "bench/studies/robust.hpp"
#include "bench/studies/tune.hpp"

namespace seatbench::bench {

// returns the exit status (1 when a held-out run diverged)
int RunTuneJob(const StudyOptions& study, const TuneSpec& spec_in);

// `distributions_file`: empty for the default distributions; returns 1 when a run diverged
int RunRobustJob(const StudyOptions& study, const RobustSpec& spec_in, const std::string& distributions_file);

// `seatbench calibrate`'s choices
struct CalibrateRequest {
  JobOptions job;  // preset, params, out, seed, duration, jobs
  int budget = 240;
  int swarm = 16;
  std::vector<std::string> layers{"mr", "ideal_semiactive"};
  std::vector<std::string> switching{"sgn"};
  std::vector<std::string> free;  // paths of PaperCalibrationSpace(); empty: all
};

// returns 0; throws std::invalid_argument naming an unknown --free parameter or switching
int RunCalibrateJob(const CalibrateRequest& o);

}  // namespace seatbench::bench
