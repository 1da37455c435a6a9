#include "bench/studies/identify.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <cstdio>
#include <stdexcept>

#include "io/format.hpp"
#include "scenarios/rng.hpp"

namespace seatbench::bench {

namespace dm = damper;

HoldoutScheme SchemeOf(const IdentifyRequest& r) {
  const int given = (r.holdout_fraction > 0.0) + !r.holdout_files.empty() + (r.kfold != 0);
  if (given > 1) {
    throw std::invalid_argument("hold out one way only: held-out files, a blocked k-fold or each file's tail");
  }
  if (r.kfold != 0 && r.kfold < 2) {
    throw std::invalid_argument("a blocked k-fold needs at least 2 blocks, got " + std::to_string(r.kfold));
  }
  if (r.kfold != 0) return HoldoutScheme::kKFold;
  if (!r.holdout_files.empty()) return HoldoutScheme::kFiles;
  return r.holdout_fraction > 0.0 ? HoldoutScheme::kTail : HoldoutScheme::kNone;
}

std::string_view SchemeName(HoldoutScheme scheme) {
  switch (scheme) {
    case HoldoutScheme::kTail:
      return "tail";
    case HoldoutScheme::kFiles:
      return "files";
    case HoldoutScheme::kKFold:
      return "kfold";
    default:
      return "none";
  }
}

std::string SchemeText(const IdentifyRequest& r) {
  switch (SchemeOf(r)) {
    case HoldoutScheme::kTail:
      return "the last " + io::FormatWith("%.3g", 100.0 * r.holdout_fraction) + " % of each data file (by time)";
    case HoldoutScheme::kFiles:
      return std::to_string(r.holdout_files.size()) + " held-out file(s), none of them fitted";
    case HoldoutScheme::kKFold:
      return "blocked " + std::to_string(r.kfold) + "-fold: each data file cut into " + std::to_string(r.kfold) +
             " contiguous time blocks, every model refitted without each block and scored on it (pooled); "
             "the parameters are the fit on all the data";
    default:
      return "nothing held out: ranked by AIC on the fitted data";
  }
}

std::vector<const damper::DamperFitEntry*> ChosenModels(const std::string& model) {
  if (model == "all") return damper::DamperFits();
  try {
    return {&damper::FindDamperFit(model)};
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("unknown damper model '" + model + "': expected " + damper::DamperFitNames() + " or all");
  }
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
  const std::vector<const damper::DamperFitEntry*> models = ChosenModels(r.model);
  IdentifyStudy out;
  out.scheme = SchemeOf(r);
  // data
  for (const auto& f : r.data_files) {
    dm::RigSeries s = dm::ReadRigCsv(f, r.csv);
    if (out.scheme == HoldoutScheme::kTail) {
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

  // fits, one after another (each spreads its swarm over options.map); with k-fold each model
  // is also fitted once per fold without the fold's blocks, on its own stream
  std::vector<dm::FileQuality> qualities;
  std::vector<std::vector<dm::RigSeries>> fold_fitted;  // per fold: what it fits
  std::vector<dm::RigSeries> blocks;                     // every fold's held-out blocks
  std::vector<std::size_t> block_fold;                   // the fold of each
  std::vector<std::pair<const dm::RigSeries*, std::size_t>> block_at;  // its file and first sample
  if (out.scheme == HoldoutScheme::kKFold) {
    for (int b = 0; b < r.kfold; ++b) {
      fold_fitted.emplace_back();
      for (const dm::RigSeries& s : out.fitted) {
        dm::BlockSplit split = dm::SplitBlock(s, b, r.kfold);
        for (dm::RigSeries* part : {&split.before, &split.after}) {
          if (part->size() > 0) fold_fitted.back().push_back(std::move(*part));
        }
        if (split.block.size() == 0) continue;
        out.folds.push_back({split.block.source, {}});
        block_at.emplace_back(&s, split.first);
        blocks.push_back(std::move(split.block));
        block_fold.push_back(static_cast<std::size_t>(b));
      }
    }
  }
  // each fit's values by name, on all the data and per fold (a fit that extends another starts
  // from it when it was fitted)
  using Values = std::map<std::string, double, std::less<>>;
  std::map<std::string, std::vector<Values>, std::less<>> done;  // [0]: all the data, [1 + b]: fold b
  const auto values_of = [](const dm::ModelFit& f) {
    Values v;
    for (const dm::FittedParam& p : f.table) v[p.name] = p.value;
    return v;
  };
  const auto options_for = [&](const damper::DamperFitEntry& m, std::size_t slot) {
    dm::IdentifyOptions o = r.options;
    const auto base = done.find(m.extends);
    if (!m.extends.empty() && base != done.end()) o.start = base->second[slot];
    return o;
  };
  for (const damper::DamperFitEntry* m : models) {
    const auto start = std::chrono::steady_clock::now();
    const auto stream = static_cast<std::uint64_t>(m->fit_order);
    std::vector<Values>& mine = done[std::string(m->name)];
    mine.resize(1 + fold_fitted.size());
    for (std::size_t b = 0; b < fold_fitted.size(); ++b) {
      scenarios::Rng rng(scenarios::DeriveSeed(r.seed, "identify_fold_" + std::to_string(b + 1), stream));
      const dm::Uniform01Fn uniform = [&rng] { return rng.Uniform01(); };
      const dm::ModelFit fold = m->fit(fold_fitted[b], options_for(*m, 1 + b), uniform, progress).fit;
      mine[1 + b] = values_of(fold);
      // a block is scored on the fold's prediction over its whole file (the model's state at
      // the block's start comes from the stroke and command before it, not from rest: a
      // restart's transient would add to every block what a tail pays once)
      for (std::size_t k = 0; k < blocks.size(); ++k) {
        if (block_fold[k] != b) continue;
        const auto [file, first] = block_at[k];
        const std::vector<double> f = dm::PredictForce(fold, *file);
        const auto from = f.begin() + static_cast<std::ptrdiff_t>(first);
        out.folds[k].quality.push_back(
            dm::CompareForces(blocks[k].force_n, std::vector<double>(from, from + static_cast<std::ptrdiff_t>(blocks[k].size()))));
      }
    }
    scenarios::Rng rng(scenarios::DeriveSeed(r.seed, "identify", stream));
    const dm::Uniform01Fn uniform = [&rng] { return rng.Uniform01(); };
    dm::FittedModel fitted = m->fit(out.fitted, options_for(*m, 0), uniform, progress);
    mine[0] = values_of(fitted.fit);
    if (fitted.tanh) out.tanh = std::move(fitted.tanh);
    out.fits.push_back(std::move(fitted.fit));
    out.fit_seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }

  // goodness of fit on every file (a fold's block by its fold's fit), and the ranking
  for (EvaluatedFile& e : out.evaluated) {
    for (const auto& f : out.fits) {
      e.forces.push_back(dm::PredictForce(f, *e.series));
      e.quality.push_back(dm::CompareForces(e.series->force_n, e.forces.back()));
    }
    qualities.push_back({e.set == "held_out", e.quality});
  }
  for (const IdentifyStudy::Fold& fold : out.folds) qualities.push_back({true, fold.quality});
  out.ranking = dm::RankFits(out.fits, qualities);
  return out;
}

}  // namespace seatbench::bench
