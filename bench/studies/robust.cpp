#include "bench/studies/robust.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "analysis/inference.hpp"
#include "bench/engine/parallel.hpp"
#include "controllers/registry.hpp"
#include "scenarios/rng.hpp"
#include "io/format.hpp"

namespace seatbench::bench {

namespace sc = controllers;

namespace {

// the nominal value of section.key in `config`; throws naming the known keys
double Nominal(const Config& config, const std::string& section, const std::string& key,
               const std::string& path) {
  Json described;
  if (section == "plant") {
    described = plant::WriteParamsWithProvenance(config.spec.plant);
  } else if (section == "damper") {
    described = plant::WriteParamsWithProvenance(config.spec.damper);
  } else {
    plant::ThrowAtPath(path, "unknown section '" + section + "'; known sections: plant, damper");
  }
  std::string known;
  for (const auto& item : described.items()) {
    if (item.value()["value"].is_number()) known += (known.empty() ? "" : ", ") + item.key();
  }
  if (!described.contains(key) || !described[key]["value"].is_number()) {
    plant::ThrowAtPath(path, "unknown numeric parameter '" + key + "'; known: " + known);
  }
  return described[key]["value"].get<double>();
}

ParameterDistribution Relative(const Config& config, const std::string& section, const std::string& key,
                               double fraction) {
  const double nominal = Nominal(config, section, key, "$." + section + "." + key);
  const double a = nominal * (1.0 - fraction);
  const double b = nominal * (1.0 + fraction);
  return {section, key, true, fraction, std::min(a, b), std::max(a, b)};
}

void Upsert(std::vector<ParameterDistribution>& list, ParameterDistribution d) {
  for (auto& existing : list) {
    if (existing.section == d.section && existing.key == d.key) {
      existing = std::move(d);
      return;
    }
  }
  list.push_back(std::move(d));
}

}  // namespace

std::vector<ParameterDistribution> DefaultDistributions(const Config& config) {
  std::vector<ParameterDistribution> d;
  d.push_back({"plant", "m_s_kg", false, 0.0, 55.0, 110.0});
  for (const char* k : {"k_s_n_per_m", "k_v_n_per_m", "k_t_n_per_m"}) d.push_back(Relative(config, "plant", k, 0.15));
  for (const char* k : {"c_s_n_s_per_m", "c_v_n_s_per_m"}) d.push_back(Relative(config, "plant", k, 0.10));
  for (const char* k : {"kd2_n_per_m_v2", "kd1_n_per_m_v", "kd0_n_per_m", "cpo2_n_s_per_m_v2",
                        "cpo1_n_s_per_m_v", "cpo0_n_s_per_m", "mf2_kg_per_v2", "mf1_kg_per_v", "mf0_kg",
                        "fy2_n_per_v2", "fy1_n_per_v", "fy0_n", "lambda2_2_s_per_m_v2",
                        "lambda2_1_s_per_m_v", "lambda2_0_s_per_m"}) {
    d.push_back(Relative(config, "damper", k, 0.10));
  }
  return d;
}

std::vector<ParameterDistribution> ParseDistributions(const Json& j, const std::string& source,
                                                      const Config& config) {
  std::vector<ParameterDistribution> list = DefaultDistributions(config);
  try {
    plant::RequireObject(j, "$");
    plant::RejectUnknownKeys(j, "$", {"plant", "damper"});
    for (const auto& section : j.items()) {
      const std::string section_path = "$." + section.key();
      plant::RequireObject(section.value(), section_path);
      for (const auto& entry : section.value().items()) {
        const std::string path = section_path + "." + entry.key();
        Nominal(config, section.key(), entry.key(), path);
        const Json& e = entry.value();
        plant::RequireObject(e, path);
        plant::RejectUnknownKeys(e, path, {"uniform", "relative"});
        if (e.size() != 1) plant::ThrowAtPath(path, "give exactly one of \"uniform\": [lo, hi] or \"relative\": fraction");
        if (e.contains("uniform")) {
          const Json& u = e["uniform"];
          if (!u.is_array() || u.size() != 2 || !u[0].is_number() || !u[1].is_number() ||
              !std::isfinite(u[0].get<double>()) || !std::isfinite(u[1].get<double>()) ||
              u[0].get<double>() > u[1].get<double>()) {
            plant::ThrowAtPath(path + ".uniform", "expected [lo, hi] with finite lo <= hi, got " + plant::ValueText(u));
          }
          Upsert(list, {section.key(), entry.key(), false, 0.0, u[0].get<double>(), u[1].get<double>()});
        } else {
          const Json& f = e["relative"];
          if (!f.is_number() || !(f.get<double>() >= 0.0 && f.get<double>() < 1.0)) {
            plant::ThrowAtPath(path + ".relative", "expected a fraction in [0, 1), got " + plant::ValueText(f));
          }
          Upsert(list, Relative(config, section.key(), entry.key(), f.get<double>()));
        }
      }
    }
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  return list;
}

std::vector<ParameterDistribution> LoadDistributionFile(const std::string& path, const Config& config) {
  return ParseDistributions(ReadJsonFile(path), path, config);
}

Json DrawSample(const std::vector<ParameterDistribution>& distributions, std::uint64_t seed, int index) {
  scenarios::Rng rng(scenarios::DeriveSeed(seed, "robust_sample", static_cast<std::uint64_t>(index)));
  Json values = Json::object();
  for (const auto& d : distributions) values[d.section][d.key] = rng.Uniform(d.lo, d.hi);
  return values;
}

RobustResult RunRobust(const Config& config, const RobustSpec& spec_in,
                       const std::vector<ParameterDistribution>& distributions,
                       const RobustProgressFn& progress) {
  RobustSpec spec = spec_in;
  if (spec.controllers.empty()) {
    for (const auto& e : sc::Registry()) spec.controllers.emplace_back(e.name);
  }
  for (const auto& c : spec.controllers) config.MakeController(c);
  config.Scenario(spec.scenario);
  if (spec.samples < 1) throw std::invalid_argument("robust: at least 1 sample");

  RobustResult result;
  result.controllers = spec.controllers;
  result.distributions = distributions;
  result.samples.resize(static_cast<std::size_t>(spec.samples));
  const EvaluationSet set{{spec.scenario}, spec.layer, 1, config.seed};
  std::mutex progress_mutex;
  std::size_t done = 0;
  ParallelFor(result.samples.size(), spec.jobs, [&](std::size_t i) {
    RobustSample& s = result.samples[i];
    s.index = static_cast<int>(i);
    s.parameters = DrawSample(distributions, spec.seed, s.index);
    try {
      const Config sampled = ParseConfig(s.parameters, config);
      s.runs = Evaluate(sampled, spec.controllers, set);
    } catch (const std::invalid_argument& e) {
      s.failed = true;
      s.message = e.what();
    }
    const std::lock_guard<std::mutex> lock(progress_mutex);
    ++done;
    if (progress) {
      progress("robust: sample " + std::to_string(s.index) + " (" + std::to_string(done) + "/" +
               std::to_string(result.samples.size()) + ")" + (s.failed ? " rejected: " + s.message : ""));
    }
  });

  for (const auto& s : result.samples) result.failed_samples += s.failed ? 1 : 0;
  for (const auto& c : spec.controllers) {
    int diverged = 0;
    for (const auto& s : result.samples) {
      for (const auto& r : s.runs) diverged += r.controller == c && r.status != RunStatus::kOk ? 1 : 0;
    }
    result.diverged[c] = diverged;
    for (const auto& m : HeadlineMetrics()) {
      std::vector<double> values;
      MetricSpread spread;
      for (const auto& s : result.samples) {
        const std::vector<double> v = MetricValues(s.runs, c, spec.scenario, m);
        if (v.empty() || !std::isfinite(v.front())) continue;
        values.push_back(v.front());
        if (spread.worst_sample < 0 || v.front() > spread.worst) {
          spread.worst = v.front();
          spread.worst_sample = s.index;
        }
      }
      spread.n = static_cast<int>(values.size());
      if (!values.empty()) {
        spread.median = analysis::Quantile(values, 0.5);
        spread.p05 = analysis::Quantile(values, 0.05);
        spread.p95 = analysis::Quantile(values, 0.95);
      }
      result.spread[c][m] = spread;
    }
  }
  return result;
}

Json RobustJson(const RobustResult& r, const RobustSpec& spec) {
  auto num = [](double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); };
  Json j;
  j["kind"] = "robust";
  j["settings"] = {{"scenario", spec.scenario}, {"layer", std::string(plant::EnumToString(spec.layer))},
                   {"samples", spec.samples}, {"seed", spec.seed},
                   {"quantiles", "linear interpolation between order statistics (type 7)"}};
  for (const auto& d : r.distributions) {
    Json e = {{"lo", d.lo}, {"hi", d.hi}, {"provenance", "Assumed"}};
    if (d.relative) {
      e["relative"] = d.fraction;
    } else {
      e["uniform"] = {d.lo, d.hi};
    }
    j["distributions"][d.section][d.key] = e;
  }
  for (const auto& c : r.controllers) {
    j["controllers"][c]["diverged_runs"] = r.diverged.at(c);
    for (const auto& [m, s] : r.spread.at(c)) {
      j["controllers"][c]["metrics"][m] = {{"median", num(s.median)}, {"p05", num(s.p05)}, {"p95", num(s.p95)},
                                           {"worst", num(s.worst)}, {"worst_sample", s.worst_sample},
                                           {"n", s.n}};
    }
  }
  j["failed_samples"] = r.failed_samples;
  j["samples"] = Json::array();
  for (const auto& s : r.samples) {
    Json e = {{"index", s.index}, {"parameters", s.parameters}, {"rejected", s.failed}};
    if (s.failed) e["message"] = s.message;
    for (const auto& run : s.runs) {
      Json metrics = Json::object();
      for (const auto& m : HeadlineMetrics()) {
        const auto it = run.metrics.find(m);
        metrics[m] = it == run.metrics.end() ? Json(nullptr) : num(it->second);
      }
      e["runs"][run.controller] = {{"status", run.status == RunStatus::kOk ? "ok" : "diverged"},
                                   {"message", run.message}, {"metrics", metrics}};
    }
    j["samples"].push_back(e);
  }
  return j;
}

}  // namespace seatbench::bench
