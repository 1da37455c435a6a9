// Shared pieces of the matrix-running commands.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <thread>

#include "bench/results/atomic_output.hpp"
#include "bench/cli/cli.hpp"
#include "bench/engine/parallel.hpp"
#include "bench/engine/preset.hpp"
#include "bench/results/results_io.hpp"
#include "damper/registry.hpp"
#include "io/format.hpp"

namespace seatbench::bench {

namespace sc = controllers;

CLI::Validator SeedValidator() {
  return CLI::Validator(
      [](std::string& text) {
        std::uint64_t v = 0;
        return text.find('-') == std::string::npos && CLI::detail::lexical_cast(text, v)
                   ? std::string()
                   : "expected an integer from 0 to 2^64 - 1, got " + text;
      },
      "SEED >= 0");
}

CLI::Validator NumberIn(double min, double max, bool min_open) {
  // max = infinity: any finite number above min, "(0, inf)"
  const bool unbounded = std::isinf(max);
  std::ostringstream range;
  range << (min_open ? "(" : "[") << min << ", " << max << (unbounded ? ")" : "]");
  return CLI::Validator(
      [min, max, min_open, unbounded, text = range.str()](std::string& input) {
        double v = 0.0;
        const bool ok = CLI::detail::lexical_cast(input, v) && !std::isnan(v) && (min_open ? v > min : v >= min) &&
                        (unbounded ? std::isfinite(v) : v <= max);
        return ok ? std::string() : "expected a number in " + text + ", got " + io::Shorten(input);
      },
      "NUMBER in " + range.str());
}

CLI::Validator DamperModelValidator(bool with_all) {
  return CLI::Validator(
      [with_all](std::string& input) {
        if (with_all && input == "all") return std::string();
        try {
          // identify (with_all) takes every fit, a model's own or a variant
          if (with_all) {
            damper::FindDamperFit(input);
          } else {
            damper::FindDamperModel(input);
          }
        } catch (const std::invalid_argument& e) {
          return std::string(e.what()) + (with_all ? ", or all" : "");
        }
        return std::string();
      },
      "");
}

std::string DamperModelChoices() {
  std::string out;
  for (const damper::DamperModelEntry& e : damper::DamperRegistry()) out += (out.empty() ? "" : " | ") + std::string(e.name);
  return out;
}

std::string DamperFitChoices() {
  std::string out;
  for (const damper::DamperFitEntry* f : damper::DamperFits()) out += (out.empty() ? "" : " | ") + std::string(f->name);
  return out;
}

void AddPresetOption(CLI::App& cmd, std::string& preset) {
  cmd.add_option("--preset", preset,
                 "parameter preset applied before --params: " + PresetNames() + ", or a preset file (.json)");
}

void AddParamsOption(CLI::App& cmd, std::vector<std::string>& params_files, const std::string& doc) {
  cmd.add_option("--params", params_files, doc + "; repeat it for several files, applied in order")
      ->allow_extra_args(false)
      ->check(CLI::ExistingFile);
}

void AddParameterOptions(CLI::App& cmd, std::string& preset, std::vector<std::string>& params_files,
                         const std::string& params_doc) {
  AddPresetOption(cmd, preset);
  AddParamsOption(cmd, params_files, params_doc);
}

void AddJobOptions(CLI::App& cmd, JobOptions& o, const std::string& default_out) {
  o.out_dir = default_out;
  AddParameterOptions(cmd, o.preset, o.params_files,
                      "JSON parameter file overriding the embedded defaults (see `seatbench list parameters`)");
  cmd.add_option("--out", o.out_dir, "results folder (replaced atomically when the job completes)")
      ->capture_default_str();
  cmd.add_option("--seed", o.seed, "base seed of the random roads (default: 1, or the file's)")
      ->check(SeedValidator());
  cmd.add_option("--duration", o.duration_s, "simulated seconds per run (default: 50)")
      ->check(CLI::Validator(
          [](std::string& text) {
            double v = 0.0;  // nan fails the comparison; inf fails Validate()
            return CLI::detail::lexical_cast(text, v) && v > 0.0 ? std::string()
                                                                 : "expected seconds > 0, got " + text;
          },
          "SECONDS > 0"));
  cmd.add_option("--repetitions", o.repetitions, "seeds per random scenario (default: the matrix's)")
      ->check(CLI::Range(1, 1000));
  cmd.add_flag("--save-series", o.save_series, "also write one CSV time series per run");
  cmd.add_option("--series-rate", o.series_rate_hz,
                 "rate of the saved series (Hz): every k-th control sample, k = control rate / this, "
                 "without a filter (default: the control rate; a 10 s run at 1 kHz is about 3 MB)")
      ->check(NumberIn(0.0, 1e9, true));
  o.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  cmd.add_option("--jobs", o.jobs, "runs simulated in parallel (results do not depend on it)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
}

void AddPlantOptions(CLI::App& cmd, PlantOptions& o) {
  o.settings.duration_s = 10.0;
  AddParameterOptions(cmd, o.settings.preset, o.settings.params_files, "JSON parameter file over the embedded defaults");
  cmd.add_option("--scenario", o.scenario, "the excitation (seatbench list scenarios); a random one's road is "
                 "repetition 0 of a matrix with the same --seed")
      ->capture_default_str();
  cmd.add_option("--layer", o.layer, "actuation layer: ideal_active, ideal_semiactive, mr, hil")->capture_default_str();
  cmd.add_option("--duration", o.settings.duration_s, "simulated seconds (one control period of plant per cycle)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--seed", o.settings.seed, "base seed of the random roads (default: 1, or the file's)")
      ->check(SeedValidator());
}

}  // namespace seatbench::bench
