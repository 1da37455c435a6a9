// The identify study's hold-out schemes: a blocked k-fold on a synthetic file of a known model
// finds its noise floor, the scheme is reported, and two schemes at once are refused.
#include "bench/studies/identify.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>

#include "damper/rig_synth.hpp"
#include "scenarios/rng.hpp"
#include "tests/bench/cli_runner.hpp"

namespace seatbench::bench {
namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::WithinRel;

// 4 s of a lagged Bingham damper (random stroke and command, 1 kHz) with force noise 2 % of
// its RMS, written as a rig CSV; `sigma` gets the noise's standard deviation
std::string SyntheticFile(const std::filesystem::path& dir, double& sigma) {
  damper::BinghamParams truth;
  truth.eta_per_s = 80.0;
  truth.phi_max_v = 2.5;
  damper::SynthExcitation e;
  e.kind = damper::ExcitationKind::kRandom;
  e.amplitude_m = 0.005;
  e.duration_s = 4.0;
  e.sample_rate_hz = 1000.0;
  damper::SynthVoltage v;
  v.kind = damper::VoltageKind::kRandom;
  v.high_v = 2.5;
  v.step_s = 0.1;
  damper::SynthNoise n;
  n.force_fraction = 0.02;
  scenarios::Rng rng(scenarios::DeriveSeed(5, "identify_test", 0));
  const damper::RigSeries clean = damper::SynthesizeRig(truth, e, v, {}, damper::RandomSourceOf(rng));
  scenarios::Rng rng2(scenarios::DeriveSeed(5, "identify_test", 0));
  const damper::RigSeries s = damper::SynthesizeRig(truth, e, v, n, damper::RandomSourceOf(rng2));
  double sum2 = 0.0;
  for (const double f : clean.force_n) sum2 += f * f;
  sigma = 0.02 * std::sqrt(sum2 / static_cast<double>(clean.size()));
  std::string path = (dir / "bingham.csv").string();
  std::ofstream(path) << damper::RigCsvText(s, true);
  return path;
}

TEST_CASE("identify: a blocked k-fold on a known model's data finds its noise floor", "[identify][kfold]") {
  const auto dir = testing::Scratch("identify_kfold");
  double sigma = 0.0;
  IdentifyRequest r;
  r.data_files = {SyntheticFile(dir, sigma)};
  r.model = "bingham";
  r.kfold = 4;
  r.options.pso.swarm_size = 16;
  r.options.pso.iterations = 40;
  r.options.phi_max_v = 2.5;
  const IdentifyStudy s = RunIdentify(r);
  CHECK(s.scheme == HoldoutScheme::kKFold);
  CHECK(s.by_held_out());
  REQUIRE(s.folds.size() == 4);
  CHECK_THAT(s.folds[1].source, Contains("(block 2/4)"));
  CHECK(s.evaluated.size() == 1);  // the blocks are scored by their folds' fits only
  // the noise floor of the pooled k-fold NRMSE: σ over the blocks' pooled std, each about its
  // own mean (a block's force varies less than the file's: its command levels are fewer)
  double sst = 0.0;
  for (int b = 0; b < 4; ++b) {
    const std::vector<double>& f = damper::SplitBlock(s.fitted.front(), b, 4).block.force_n;
    const double mean = std::accumulate(f.begin(), f.end(), 0.0) / static_cast<double>(f.size());
    for (const double v : f) sst += (v - mean) * (v - mean);
  }
  const double floor = sigma / std::sqrt(sst / static_cast<double>(s.fitted.front().size()));
  const double held_out = s.ranking.front().held_out_nrmse;
  for (const auto& f : s.folds) UNSCOPED_INFO(f.source << ": NRMSE " << f.quality[0].nrmse);
  INFO("k-fold NRMSE " << held_out << ", noise floor " << floor << ", fitted " << s.ranking.front().fitted_nrmse);
  // what is left on the blocks, fitted without them, is the noise
  CHECK_THAT(held_out, WithinRel(floor, 0.05));
  CHECK(held_out >= s.ranking.front().fitted_nrmse);
  CHECK_THAT(SchemeText(r), Contains("blocked 4-fold"));
}

TEST_CASE("identify: one hold-out scheme at a time, the tail only when nothing else is given",
          "[identify][holdout]") {
  IdentifyRequest r;
  CHECK(SchemeOf(r) == HoldoutScheme::kNone);
  r.holdout_fraction = 0.3;
  CHECK(SchemeOf(r) == HoldoutScheme::kTail);
  r.kfold = 5;
  CHECK_THROWS_WITH(SchemeOf(r), Contains("hold out one way only"));
  r.holdout_fraction = 0.0;
  CHECK(SchemeOf(r) == HoldoutScheme::kKFold);
  r.holdout_files = {"other.csv"};
  CHECK_THROWS_WITH(SchemeOf(r), Contains("hold out one way only") && !Contains("--"));
  r.kfold = 0;
  CHECK(SchemeOf(r) == HoldoutScheme::kFiles);
  r.holdout_files.clear();
  r.kfold = 1;
  CHECK_THROWS_WITH(SchemeOf(r), Contains("at least 2 blocks") && !Contains("--"));
}

}  // namespace
}  // namespace seatbench::bench
