// seatbench damper synth: synthetic damper rig data (any forward model, sinusoidal or
// band-limited random stroke, constant, stepped or random voltage, sensor noise, seeded)
// written as a rig CSV that `seatbench identify` reads.
#include <memory>
#include <stdexcept>

#include "bench/cli/cli.hpp"
#include "bench/jobs/damper_job.hpp"

namespace seatbench::bench {

namespace dm = damper;

namespace {

// the request, with what the command line gives as text beside it
struct SynthCli {
  SynthRequest request;
  std::string excitation = "sine";
  std::vector<double> band_hz;
  double voltage_v = 0.0;
  std::vector<double> voltage_steps;
  std::vector<double> voltage_random;
  double step_s = 1.0;
};

// the options as a request: the excitation and voltage parsed
SynthRequest Request(const SynthCli& c) {
  SynthRequest r = c.request;
  if (!plant::EnumFromString(c.excitation, r.excitation.kind)) {
    throw std::invalid_argument("--excitation '" + c.excitation + "': expected one of " +
                                plant::EnumChoices<dm::ExcitationKind>());
  }
  if (!c.band_hz.empty()) {
    if (c.band_hz.size() != 2) throw std::invalid_argument("--band expects LOW,HIGH in Hz");
    r.excitation.band_low_hz = c.band_hz[0];
    r.excitation.band_high_hz = c.band_hz[1];
  }
  dm::SynthVoltage& voltage = r.voltage;
  voltage.step_s = c.step_s;
  if (!c.voltage_steps.empty()) {
    voltage.kind = dm::VoltageKind::kSteps;
    voltage.levels_v = c.voltage_steps;
  } else if (!c.voltage_random.empty()) {
    if (c.voltage_random.size() != 2) throw std::invalid_argument("--voltage-random expects LOW,HIGH in V");
    voltage.kind = dm::VoltageKind::kRandom;
    voltage.low_v = c.voltage_random[0];
    voltage.high_v = c.voltage_random[1];
  } else {
    voltage.levels_v = {c.voltage_v};
  }
  return r;
}

}  // namespace

CliCommand AddDamperCommand(CLI::App& app) {
  auto c = std::make_shared<SynthCli>();
  CLI::App* damper = app.add_subcommand("damper", "MR damper tools (synthetic rig data).");
  damper->require_subcommand(1);
  CLI::App* synth = damper->add_subcommand(
      "synth",
      "Synthetic rig data from a forward model (tanh = Table 1, bouc_wen = Spencer 1997, bingham) "
      "as a CSV with time_s, displacement_m, force_n, voltage_v (and exact velocity_m_per_s, "
      "acceleration_m_per_s2 with --with-derivatives).");
  synth->add_option("--model", c->request.model, DamperModelChoices())
      ->check(DamperModelValidator(false))
      ->capture_default_str();
  synth->add_option("--model-params", c->request.model_params,
                    "JSON object of the model's parameters, or identify's damper.json (a \"damper\" "
                    "section for tanh, a \"plant_damper\" section for the others)")
      ->check(CLI::ExistingFile);
  synth->add_option("--excitation", c->excitation, "sine | random (band-limited)")
      ->capture_default_str();
  synth->add_option("--amplitude", c->request.excitation.amplitude_m, "sine amplitude, or random RMS (m)")
      ->capture_default_str();
  synth->add_option("--frequency", c->request.excitation.frequency_hz, "sine frequency (Hz)")->capture_default_str();
  synth->add_option("--band", c->band_hz, "random: LOW,HIGH band of the stroke spectrum (Hz)")
      ->delimiter(',');
  synth->add_option("--duration", c->request.excitation.duration_s, "record length (s)")->capture_default_str();
  synth->add_option("--rate", c->request.excitation.sample_rate_hz, "sample rate (Hz)")->capture_default_str();
  synth->add_option("--warmup", c->request.excitation.warmup_s, "simulated before t = 0 and dropped (s)")
      ->capture_default_str();
  auto* constant = synth->add_option("--voltage", c->voltage_v, "constant voltage (V)")
                       ->capture_default_str();
  auto* steps = synth->add_option("--voltage-steps", c->voltage_steps,
                                  "voltage levels held --step each, in turn (V, comma separated)")
                    ->delimiter(',');
  auto* random = synth->add_option("--voltage-random", c->voltage_random,
                                   "LOW,HIGH: a uniform random level every --step (V)")
                     ->delimiter(',');
  constant->excludes(steps)->excludes(random);
  steps->excludes(random);
  synth->add_option("--step", c->step_s, "hold time of a voltage level (s)")->capture_default_str();
  synth->add_option("--force-noise", c->request.noise.force_fraction,
                    "force noise sigma as a fraction of the force RMS (0.01 = 1 %)")
      ->capture_default_str();
  synth->add_option("--force-noise-n", c->request.noise.force_n, "additional absolute force noise sigma (N)")
      ->capture_default_str();
  synth->add_option("--disp-noise", c->request.noise.displacement_m, "displacement noise sigma (m)")
      ->capture_default_str();
  synth->add_option("--seed", c->request.seed, "seed of the random excitation, voltage and noise")
      ->check(SeedValidator())
      ->capture_default_str();
  synth->add_flag("--with-derivatives", c->request.with_derivatives,
                  "also write the exact velocity and acceleration columns");
  synth->add_option("--out", c->request.out, "CSV file to write (default or '-': standard output)");
  return {damper, [c] { return RunDamperSynthJob(Request(*c)); }};
}

}  // namespace seatbench::bench
