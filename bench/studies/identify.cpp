#include "bench/studies/identify.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "io/format.hpp"
#include "scenarios/rng.hpp"

namespace seatbench::bench {

namespace dm = damper;

std::vector<const damper::DamperModelEntry*> ChosenModels(const std::string& model) {
  std::vector<const damper::DamperModelEntry*> all;
  for (const damper::DamperModelEntry& e : damper::DamperRegistry()) all.push_back(&e);
  std::sort(all.begin(), all.end(), [](const auto* a, const auto* b) { return a->fit_order < b->fit_order; });
  if (model == "all") return all;
  std::string names;
  for (const damper::DamperModelEntry* e : all) {
    if (e->name == model) return {e};
    names += std::string(e->name) + ", ";
  }
  throw std::invalid_argument("unknown damper model '" + model + "': expected " + names.substr(0, names.size() - 2) + " or all");
}

std::vector<std::string> HeldRunLines(const dm::RigSeries& s, bool excluded) {
  std::vector<std::string> lines;
  for (const auto& run : s.report.clipped_runs) {
    lines.push_back(s.source + ": " + run.channel + " held at " + io::FormatWith("%.6g", run.value) + " for " +
                    std::to_string(run.samples) + " samples (lines " + std::to_string(run.first_line) + "-" +
                    std::to_string(run.last_line) + "), " +
                    (run.clipped ? "clipped at the channel's extreme" : "pinned inside its range") + "; " +
                    (excluded ? "excluded (--exclude-clipped)" : "kept: --exclude-clipped drops it"));
  }
  return lines;
}

IdentifyStudy RunIdentify(const IdentifyRequest& r, const IdentifyLogFn& say, const dm::IdentifyProgressFn& progress) {
  const std::vector<const damper::DamperModelEntry*> models = ChosenModels(r.model);
  IdentifyStudy out;
  // data
  for (const auto& f : r.data_files) {
    dm::RigSeries s = dm::ReadRigCsv(f, r.csv);
    if (r.holdout_fraction > 0.0) {
      auto [head, tail] = dm::SplitTail(s, r.holdout_fraction);
      out.fitted.push_back(std::move(head));
      if (tail.size() > 0) out.held_out.push_back(std::move(tail));
    } else {
      out.fitted.push_back(std::move(s));
    }
  }
  for (const auto& f : r.holdout_files) out.held_out.push_back(dm::ReadRigCsv(f, r.csv));
  for (const auto& s : out.fitted) out.evaluated.push_back({&s, "fitted", {}, {}});
  for (const auto& s : out.held_out) out.evaluated.push_back({&s, "held_out", {}, {}});
  if (say) {
    for (const EvaluatedFile& e : out.evaluated) {
      const dm::RigSeries& s = *e.series;
      std::string line = "read " + s.source + ": " + std::to_string(s.size()) + " samples at " +
                         io::FormatWith("%.1f", s.report.sample_rate_hz) + " Hz";
      if (s.report.skipped_rows > 0) line += ", " + std::to_string(s.report.skipped_rows) + " bad rows skipped";
      say(line);
      for (const std::string& w : HeldRunLines(s, r.csv.exclude_clipped)) say("warning: " + w);
    }
  }

  // fits, one after another (each spreads its swarm over options.map)
  for (const damper::DamperModelEntry* m : models) {
    scenarios::Rng rng(scenarios::DeriveSeed(r.seed, "identify", static_cast<std::uint64_t>(m->fit_order)));
    const dm::Uniform01Fn uniform = [&rng] { return rng.Uniform01(); };
    dm::FittedModel fitted = m->fit(out.fitted, r.options, uniform, progress);
    if (fitted.tanh) out.tanh = std::move(fitted.tanh);
    out.fits.push_back(std::move(fitted.fit));
  }

  // goodness of fit on every file, and the ranking
  std::vector<dm::FileQuality> qualities;
  for (EvaluatedFile& e : out.evaluated) {
    for (const auto& f : out.fits) {
      e.forces.push_back(dm::PredictForce(f, *e.series));
      e.quality.push_back(dm::CompareForces(e.series->force_n, e.forces.back()));
    }
    qualities.push_back({e.set == "held_out", e.quality});
  }
  out.ranking = dm::RankFits(out.fits, qualities);
  return out;
}

}  // namespace seatbench::bench
