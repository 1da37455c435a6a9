// seatbench identify: damper models fitted to rig data (docs/model.md §3.4–3.5, paper eq. 26);
// the options, parsed into an IdentifyRequest for RunIdentifyJob (bench/jobs/identify_job.hpp).
#include <memory>
#include <stdexcept>
#include <thread>

#include "bench/cli/cli.hpp"
#include "bench/jobs/identify_job.hpp"
#include "bench/jobs/points_job.hpp"

namespace seatbench::bench {

namespace dm = damper;

namespace {

// the request, with what the command line gives as text beside it
struct IdentifyCli {
  IdentifyRequest request;
  std::string out_dir = "results/out/identify";
  std::string time_unit = "s", disp_unit = "m", force_unit = "N";
  double constant_voltage_v = -1.0;  // < 0: from the voltage column
  std::string mode = "auto";
  std::string negative = "clamp";
  bool no_lag = false;
  int jobs = 1;
  std::vector<std::string> bounds;
  bool no_lm = false;
  PointsRequest points;  // --points
  std::string underdetermined = "prior";
};

// --points: the request, its messages naming the options
int RunPoints(const IdentifyCli& c, const CLI::App& cmd) {
  if (!c.request.data_files.empty() || !c.request.holdout_files.empty()) {
    throw std::invalid_argument("--points replaces the rig files: give either rig CSV files or --points FILE");
  }
  if (c.request.model == "all") {
    throw std::invalid_argument("--points fits one model: choose --model " + DamperModelChoices());
  }
  // the options of rig time series mean nothing to peak-force points: refused, not ignored
  for (const char* name : {"--holdout-fraction", "--time-col", "--disp-col", "--force-col", "--voltage-col", "--vel-col",
                           "--acc-col", "--voltage", "--time-unit", "--disp-unit", "--force-unit", "--exclude-clipped",
                           "--skip-bad-rows", "--sg-window", "--sg-order", "--voltage-tol", "--mode", "--no-lag",
                           "--negative-command", "--bouc-wen-iterations"}) {
    if (cmd.get_option(name)->count() > 0) {
      throw std::invalid_argument(std::string(name) + " reads rig time series; --points fits peak forces without it");
    }
  }
  PointsRequest r = c.points;
  r.model = c.request.model;
  r.seed = c.request.seed;
  if (!plant::EnumFromString(c.underdetermined, r.options.underdetermined)) {
    throw std::invalid_argument("--underdetermined '" + c.underdetermined + "': expected one of " +
                                plant::EnumChoices<dm::UnderdeterminedPolicy>());
  }
  if (cmd.get_option("--swarm")->count() > 0) r.options.solver.pso.swarm_size = c.request.options.pso.swarm_size;
  if (cmd.get_option("--iterations")->count() > 0) r.options.solver.pso.iterations = c.request.options.pso.iterations;
  r.options.solver.refine_lm = !c.no_lm;
  try {
    return RunPointsJob(r, c.jobs, c.out_dir);
  } catch (const dm::UnderdeterminedFit& e) {
    throw std::invalid_argument(std::string(e.what()) +
                                " (--underdetermined prior holds them at the scaled prior instead)");
  }
}

// "k_d=0:50000" → bounds["k_d"]
void ParseBounds(const std::vector<std::string>& specs, dm::IdentifyOptions& o) {
  for (const auto& spec : specs) {
    const auto eq = spec.find('=');
    const auto colon = spec.find(':', eq == std::string::npos ? 0 : eq);
    double lo = 0.0, hi = 0.0;
    std::size_t used_lo = 0, used_hi = 0;
    bool ok = eq != std::string::npos && colon != std::string::npos;
    if (ok) {
      try {
        const std::string lo_text = spec.substr(eq + 1, colon - eq - 1);
        const std::string hi_text = spec.substr(colon + 1);
        lo = std::stod(lo_text, &used_lo);
        hi = std::stod(hi_text, &used_hi);
        ok = used_lo == lo_text.size() && used_hi == hi_text.size();
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok) {
      throw std::invalid_argument("--bound '" + spec + "': expected NAME=LOWER:UPPER, e.g. k_d=0:50000");
    }
    o.bounds[spec.substr(0, eq)] = {lo, hi};
  }
}

// the options as a request: units, modes and bounds parsed
IdentifyRequest Request(const IdentifyCli& c) {
  IdentifyRequest r = c.request;
  dm::RigCsvOptions& csv = r.csv;
  csv.time_unit = dm::ParseTimeUnit(c.time_unit);
  csv.length_unit = dm::ParseLengthUnit(c.disp_unit);
  csv.force_unit = dm::ParseForceUnit(c.force_unit);
  if (c.constant_voltage_v >= 0.0) csv.constant_voltage_v = c.constant_voltage_v;
  dm::IdentifyOptions& opt = r.options;
  if (!plant::EnumFromString(c.mode, opt.mode)) {
    throw std::invalid_argument("--mode '" + c.mode + "': expected one of " +
                                plant::EnumChoices<dm::IdentifyMode>());
  }
  if (!plant::EnumFromString(c.negative, opt.negative_command)) {
    throw std::invalid_argument("--negative-command '" + c.negative + "': expected one of " +
                                plant::EnumChoices<dm::NegativeCommand>());
  }
  opt.refine_lm = !c.no_lm;
  opt.lag = !c.no_lag;
  opt.voltage_tolerance_v = csv.voltage_tolerance_v;
  ParseBounds(c.bounds, opt);
  return r;
}

}  // namespace

CliCommand AddIdentifyCommand(CLI::App& app) {
  auto c = std::make_shared<IdentifyCli>();
  CLI::App* cmd = app.add_subcommand(
      "identify",
      "Fit MR damper models to rig data by PSO (eq. 26) and Levenberg-Marquardt: the modified tanh "
      "(paper eq. 7, Table 1), Bouc-Wen (Spencer 1997) and Bingham, each with the command lag; "
      "parameters with standard errors, goodness of fit on fitted and held-out data, force loops, "
      "and damper.json of the best model for `seatbench run --params`. With --points, one model fitted to "
      "datasheet points (peak forces of sine tests) instead. Exit 1 when no fitted model "
      "is a physical damper, 2 on unusable input.");
  cmd->add_option("data", c->request.data_files,
                  "rig CSV files (one test voltage each, or a voltage column); not with --points")
      ->check(CLI::ExistingFile);
  cmd->add_option("--points", c->points.file,
                  "datasheet points instead of rig files: a CSV of sine tests with columns amplitude_m, "
                  "frequency_hz, command_v or command_a (the unit in the name), peak_force_n and optionally "
                  "velocity_m_per_s (checked against 2 pi f A); --model is fitted to the peak forces "
                  "(docs/model.md 3.6)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--underdetermined", c->underdetermined,
                  "--points: prior (hold what the points do not determine at the model's defaults, scaled) "
                  "or refuse (exit 2 instead)")
      ->capture_default_str();
  cmd->add_option("--out", c->out_dir, "results folder (replaced atomically)")->capture_default_str();
  auto* holdout_file = cmd->add_option("--holdout-file,--holdout", c->request.holdout_files,
                                       "rig CSV files used only to check the fit (--holdout: the same)")
                           ->check(CLI::ExistingFile);
  auto* kfold = cmd->add_option("--kfold", c->request.kfold,
                                "blocked K-fold: cut each data file into K contiguous time blocks, refit every "
                                "model without each block and rank by the pooled NRMSE on the blocks (K+1 fits "
                                "per model)")
                    ->check(CLI::Range(2, 50));
  cmd->add_option("--holdout-fraction", c->request.holdout_fraction,
                  "hold out the last fraction of each data file (by time); only without --holdout-file and --kfold")
      ->check(NumberIn(0.0, 0.9))
      ->excludes(holdout_file)
      ->excludes(kfold)
      ->capture_default_str();
  kfold->excludes(holdout_file);
  cmd->add_option("--time-col", c->request.csv.time_col, "time column")->capture_default_str();
  cmd->add_option("--disp-col", c->request.csv.disp_col, "displacement (stroke) column")->capture_default_str();
  cmd->add_option("--force-col", c->request.csv.force_col, "force column")->capture_default_str();
  cmd->add_option("--voltage-col", c->request.csv.voltage_col, "command voltage column")->capture_default_str();
  cmd->add_option("--vel-col", c->request.csv.vel_col,
                  "velocity column (default: velocity_m_per_s if present, else Savitzky-Golay)");
  cmd->add_option("--acc-col", c->request.csv.acc_col,
                  "acceleration column (default: acceleration_m_per_s2 if present, else Savitzky-Golay)");
  cmd->add_option("--voltage", c->constant_voltage_v,
                  "voltage of files without a voltage column (V)")
      ->check(NumberIn(0.0, 24.0));
  cmd->add_option("--time-unit", c->time_unit, "s or ms")->capture_default_str();
  cmd->add_option("--disp-unit", c->disp_unit,
                  "m, cm or mm (also for velocity and acceleration columns, per s and s^2)")
      ->capture_default_str();
  cmd->add_option("--force-unit", c->force_unit, "N or kN")->capture_default_str();
  cmd->add_flag("--exclude-clipped", c->request.csv.exclude_clipped,
                "drop the samples of held channels (runs of identical values: clipped at an extreme, "
                "or pinned); a dropped stretch splits the file like a time gap");
  cmd->add_flag("--skip-bad-rows", c->request.csv.skip_bad_rows,
                "skip (and count) rows with missing or non-numeric values instead of failing");
  cmd->add_option("--sg-window", c->request.csv.savitzky_golay.window,
                  "Savitzky-Golay window in samples, odd (0: ~20 ms)")
      ->capture_default_str();
  cmd->add_option("--sg-order", c->request.csv.savitzky_golay.order, "Savitzky-Golay polynomial order")
      ->capture_default_str();
  cmd->add_option("--voltage-tol", c->request.csv.voltage_tolerance_v,
                  "a file whose voltage spans at most this is a constant-voltage file (V)")
      ->capture_default_str();
  cmd->add_option("--mode", c->mode, "tanh fit: auto | per_voltage | direct (time-varying voltage)")
      ->capture_default_str();
  cmd->add_option("--model", c->request.model,
                  DamperFitChoices() + " | all (fit each, rank by held-out NRMSE, else AIC, and "
                  "write damper.json for the best; bouc_wen_* are Bouc-Wen dampers with more parameters free)")
      ->check(DamperModelValidator(true))
      ->capture_default_str();
  cmd->add_flag("--no-lag", c->no_lag, "fit without the command lag du/dt = -eta (u - phi)");
  cmd->add_option("--negative-command", c->negative,
                  "a command below 0 V acts as 0 V (clamp) or as its magnitude (abs)")
      ->capture_default_str();
  c->jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  cmd->add_option("--jobs", c->jobs, "threads evaluating the swarm (results do not depend on it)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--swarm", c->request.options.pso.swarm_size, "PSO particles")->capture_default_str();
  cmd->add_option("--iterations", c->request.options.pso.iterations, "PSO iterations (tanh, bingham)")
      ->capture_default_str();
  cmd->add_option("--bouc-wen-iterations", c->request.options.bouc_wen_iterations,
                  "PSO iterations of the Bouc-Wen fit (each costs 10-20 tanh evaluations)")
      ->check(CLI::Range(1, 10000000))
      ->capture_default_str();
  cmd->add_option("--seed", c->request.seed, "seed of the PSO's random numbers")
      ->check(SeedValidator())
      ->capture_default_str();
  cmd->add_flag("--no-lm", c->no_lm, "skip the Levenberg-Marquardt refinement");
  cmd->add_option("--bound", c->bounds,
                  "NAME=LOWER:UPPER overriding a default bound of the tanh fit (k_d, c_po, m_f, f_y, lambda1, "
                  "lambda2, f0; LOWER = UPPER fixes it)");
  cmd->add_option("--phi-max", c->request.options.phi_max_v,
                  "phi_max_v of the fitted damper (V; default: the 99.9th percentile of the command)");
  return {cmd, [c, cmd] {
            if (!c->points.file.empty()) return RunPoints(*c, *cmd);
            if (c->request.data_files.empty()) {
              throw std::invalid_argument("identify: give rig CSV files or --points FILE (seatbench identify --help)");
            }
            return RunIdentifyJob(Request(*c), c->jobs, c->out_dir);
          }};
}

}  // namespace seatbench::bench
