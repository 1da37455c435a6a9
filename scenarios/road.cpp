#include "scenarios/road.hpp"

#include "io/csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "scenarios/rng.hpp"

namespace seatbench::scenarios {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// samples between re-synchronisations of the harmonic phasors
constexpr std::size_t kPhasorBlock = 1024;

// range-checks every field; the validator only reads, VisitFields is non-const by convention
template <class Params>
void ValidateParams(const Params& params, const char* prefix) {
  plant::ValidateFields(const_cast<Params&>(params), prefix);
}

void CheckPositive(std::string_view name, double value, std::string_view unit) {
  plant::CheckRange(
      "", name, value,
      plant::FieldMeta{.unit = unit, .provenance = plant::Provenance::kAssumed, .min = 0.0, .max = plant::kInf, .min_open = true, .doc = ""});
}

void CheckBelowNyquist(std::string_view what, double frequency_hz, double dt_s) {
  const double nyquist_hz = 0.5 / dt_s;
  if (!(frequency_hz < nyquist_hz)) {
    std::ostringstream out;
    out << what << " = " << frequency_hz << " Hz is not below the Nyquist frequency " << nyquist_hz
        << " Hz of dt_s = " << dt_s << " s";
    throw std::invalid_argument(out.str());
  }
}

// exact AR(1) sampling of a stationary OU process with rate a and standard deviation sigma
RoadProfile GenerateOrnsteinUhlenbeck(double rate_per_s, double std_m, double duration_s,
                                      double dt_s, std::uint64_t seed) {
  const std::size_t count = RoadSampleCount(duration_s, dt_s);
  RoadProfile road{dt_s, std::vector<double>(count)};
  Rng rng(seed);
  const double decay = std::exp(-rate_per_s * dt_s);
  const double innovation_m = std_m * std::sqrt(-std::expm1(-2.0 * rate_per_s * dt_s));
  double z_m = std_m * rng.StandardNormal();
  road.z0_m[0] = z_m;
  for (std::size_t k = 1; k < count; ++k) {
    z_m = decay * z_m + innovation_m * rng.StandardNormal();
    road.z0_m[k] = z_m;
  }
  return road;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// profile

double RoadProfile::DurationS() const noexcept {
  return z0_m.empty() ? 0.0 : static_cast<double>(z0_m.size() - 1) * dt_s;
}

double RoadProfile::At(double t_s) const noexcept {
  if (z0_m.empty()) return 0.0;
  const double position = t_s / dt_s;
  if (!(position > 0.0)) return z0_m.front();
  const auto last = static_cast<double>(z0_m.size() - 1);
  if (position >= last) return z0_m.back();
  const auto k = static_cast<std::size_t>(position);
  const double fraction = position - static_cast<double>(k);
  return z0_m[k] + fraction * (z0_m[k + 1] - z0_m[k]);
}

std::size_t RoadSampleCount(double duration_s, double dt_s) {
  CheckPositive("duration_s", duration_s, "s");
  CheckPositive("dt_s", dt_s, "s");
  const double steps = duration_s / dt_s;
  constexpr double kMaxSteps = 2147483648.0;
  if (!(steps < kMaxSteps)) {
    std::ostringstream out;
    out << "duration_s / dt_s = " << duration_s << " / " << dt_s << " needs " << steps
        << " samples, more than the limit " << kMaxSteps;
    throw std::invalid_argument(out.str());
  }
  // slack absorbs the rounding of duration_s / dt_s (50 / 1e-4 = 500000.00000000006)
  return static_cast<std::size_t>(std::ceil(steps * (1.0 - 1e-9))) + 1;
}

// ---------------------------------------------------------------------------------------------
// paper road

void PaperRoadParams::Validate() const {
  ValidateParams(*this, "paper_road.");
  if (!(n_low_per_m < n0_per_m)) {
    std::ostringstream out;
    out << "paper_road.n_low_per_m = " << n_low_per_m
        << " must be below paper_road.n0_per_m = " << n0_per_m;
    throw std::invalid_argument(out.str());
  }
}

double PaperRoadStationaryStd(const PaperRoadParams& params) {
  const double f0_hz = params.n_low_per_m * params.speed_m_per_s;
  return std::sqrt(std::numbers::pi * params.intensity_q * params.n0_per_m * params.n0_per_m *
                   params.gq_n0_m3 * params.speed_m_per_s / f0_hz);
}

RoadProfile GeneratePaperRoad(const PaperRoadParams& params, double duration_s, double dt_s,
                              std::uint64_t seed) {
  params.Validate();
  const double rate_per_s = kTwoPi * params.n_low_per_m * params.speed_m_per_s;
  return GenerateOrnsteinUhlenbeck(rate_per_s, PaperRoadStationaryStd(params), duration_s, dt_s,
                                   seed);
}

// ---------------------------------------------------------------------------------------------
// sine

void SineRoadParams::Validate() const { ValidateParams(*this, "sine_road."); }

RoadProfile GenerateSineRoad(const SineRoadParams& params, double duration_s, double dt_s) {
  params.Validate();
  const std::size_t count = RoadSampleCount(duration_s, dt_s);
  CheckBelowNyquist("sine_road.frequency_hz", params.frequency_hz, dt_s);
  RoadProfile road{dt_s, std::vector<double>(count)};
  const double omega_rad_per_s = kTwoPi * params.frequency_hz;
  for (std::size_t k = 0; k < count; ++k) {
    road.z0_m[k] = params.amplitude_m * std::sin(omega_rad_per_s * static_cast<double>(k) * dt_s);
  }
  return road;
}

// ---------------------------------------------------------------------------------------------
// ISO 8608

double IsoClassGd(IsoClass iso_class) {
  static constexpr std::array<double, 8> kGdM3{16e-6,   64e-6,    256e-6,   1024e-6,
                                               4096e-6, 16384e-6, 65536e-6, 262144e-6};
  const auto index = static_cast<std::size_t>(iso_class);
  if (index >= kGdM3.size()) throw std::invalid_argument("IsoClassGd: not an ISO 8608 class");
  return kGdM3[index];
}

double IsoDisplacementPsdM3(IsoClass iso_class, double n_cycle_per_m) {
  const double ratio = n_cycle_per_m / kIsoN0CyclePerM;
  return IsoClassGd(iso_class) / (ratio * ratio);
}

void IsoRoadParams::Validate() const {
  ValidateParams(*this, "iso_road.");
  if (static_cast<std::size_t>(iso_class) >= plant::EnumNames<IsoClass>::kTable.size()) {
    throw std::invalid_argument("iso_road.iso_class is not one of " +
                                plant::EnumChoices<IsoClass>());
  }
  if (!(n_low_cycle_per_m < n_high_cycle_per_m)) {
    std::ostringstream out;
    out << "iso_road.n_low_cycle_per_m = " << n_low_cycle_per_m
        << " must be below iso_road.n_high_cycle_per_m = " << n_high_cycle_per_m;
    throw std::invalid_argument(out.str());
  }
}

double IsoRoadFilteredNoiseStd(const IsoRoadParams& params) {
  return std::sqrt(std::numbers::pi * kIsoN0CyclePerM * kIsoN0CyclePerM *
                   IsoClassGd(params.iso_class) / (2.0 * params.n_low_cycle_per_m));
}

RoadProfile GenerateIsoRoadFilteredNoise(const IsoRoadParams& params, double duration_s,
                                         double dt_s, std::uint64_t seed) {
  params.Validate();
  const double rate_per_s = kTwoPi * params.n_low_cycle_per_m * params.speed_m_per_s;
  return GenerateOrnsteinUhlenbeck(rate_per_s, IsoRoadFilteredNoiseStd(params), duration_s, dt_s,
                                   seed);
}

IsoHarmonicGrid MakeIsoHarmonicGrid(const IsoRoadParams& params) {
  params.Validate();
  const auto count = static_cast<std::size_t>(params.harmonic_count);
  const double n_low = params.n_low_cycle_per_m;
  const double n_high = params.n_high_cycle_per_m;
  IsoHarmonicGrid grid;
  grid.n_cycle_per_m.resize(count);
  grid.dn_cycle_per_m.resize(count);
  if (params.log_spacing) {
    // geometric band edges; pow from n_low each time so the last edge is n_high to rounding
    const double log_ratio = std::log(n_high / n_low);
    const double n_count = static_cast<double>(count);
    for (std::size_t i = 0; i < count; ++i) {
      const double i_d = static_cast<double>(i);
      const double lower = n_low * std::exp(log_ratio * i_d / n_count);
      const double upper = n_low * std::exp(log_ratio * (i_d + 1.0) / n_count);
      grid.n_cycle_per_m[i] = std::sqrt(lower * upper);
      grid.dn_cycle_per_m[i] = upper - lower;
    }
  } else {
    const double dn = (n_high - n_low) / static_cast<double>(count);
    for (std::size_t i = 0; i < count; ++i) {
      grid.n_cycle_per_m[i] = n_low + (static_cast<double>(i) + 0.5) * dn;
      grid.dn_cycle_per_m[i] = dn;
    }
  }
  return grid;
}

double IsoRoadHarmonicVariance(const IsoRoadParams& params) {
  const IsoHarmonicGrid grid = MakeIsoHarmonicGrid(params);
  double variance_m2 = 0.0;
  for (std::size_t i = 0; i < grid.n_cycle_per_m.size(); ++i) {
    variance_m2 +=
        IsoDisplacementPsdM3(params.iso_class, grid.n_cycle_per_m[i]) * grid.dn_cycle_per_m[i];
  }
  return variance_m2;
}

RoadProfile GenerateIsoRoadHarmonic(const IsoRoadParams& params, double duration_s, double dt_s,
                                    std::uint64_t seed) {
  const IsoHarmonicGrid grid = MakeIsoHarmonicGrid(params);
  const std::size_t count = RoadSampleCount(duration_s, dt_s);
  CheckBelowNyquist("iso_road.n_high_cycle_per_m * speed_m_per_s",
                    params.n_high_cycle_per_m * params.speed_m_per_s, dt_s);

  // harmonic tables, padded with zero amplitudes to a multiple of the 4 accumulator lanes
  constexpr std::size_t kLanes = 4;
  const std::size_t harmonics = grid.n_cycle_per_m.size();
  const std::size_t padded = (harmonics + kLanes - 1) / kLanes * kLanes;
  std::vector<double> amplitude_m(padded, 0.0);
  std::vector<double> n_cycle_per_m(padded, 0.0);
  std::vector<double> phase_rad(padded, 0.0);
  std::vector<double> step_cos(padded, 1.0);
  std::vector<double> step_sin(padded, 0.0);
  std::vector<double> re(padded, 0.0);
  std::vector<double> im(padded, 0.0);
  Rng rng(seed);
  const double dx_m = params.speed_m_per_s * dt_s;
  for (std::size_t i = 0; i < harmonics; ++i) {
    const double n = grid.n_cycle_per_m[i];
    amplitude_m[i] =
        std::sqrt(2.0 * IsoDisplacementPsdM3(params.iso_class, n) * grid.dn_cycle_per_m[i]);
    n_cycle_per_m[i] = n;
    phase_rad[i] = rng.Uniform(0.0, kTwoPi);
    step_cos[i] = std::cos(kTwoPi * n * dx_m);
    step_sin[i] = std::sin(kTwoPi * n * dx_m);
  }

  RoadProfile road{dt_s, std::vector<double>(count)};
  for (std::size_t block_start = 0; block_start < count; block_start += kPhasorBlock) {
    // exact phasors at the block start: fractional cycles keep the cos/sin argument small
    const double x0_m = params.speed_m_per_s * static_cast<double>(block_start) * dt_s;
    for (std::size_t i = 0; i < harmonics; ++i) {
      const double cycles = n_cycle_per_m[i] * x0_m;
      const double angle = kTwoPi * (cycles - std::floor(cycles)) + phase_rad[i];
      re[i] = amplitude_m[i] * std::cos(angle);
      im[i] = amplitude_m[i] * std::sin(angle);
    }
    const std::size_t block_end = std::min(count, block_start + kPhasorBlock);
    for (std::size_t k = block_start; k < block_end; ++k) {
      // independent lanes let the compiler vectorise without reassociating the sum
      double lane_sum[kLanes] = {0.0, 0.0, 0.0, 0.0};
      for (std::size_t i = 0; i < padded; i += kLanes) {
        for (std::size_t j = 0; j < kLanes; ++j) {
          const double r = re[i + j];
          const double m = im[i + j];
          lane_sum[j] += r;
          re[i + j] = r * step_cos[i + j] - m * step_sin[i + j];
          im[i + j] = r * step_sin[i + j] + m * step_cos[i + j];
        }
      }
      road.z0_m[k] = (lane_sum[0] + lane_sum[1]) + (lane_sum[2] + lane_sum[3]);
    }
  }
  return road;
}

// ---------------------------------------------------------------------------------------------
// chirp

void ChirpParams::Validate() const { ValidateParams(*this, "chirp_road."); }

double ChirpInstantaneousFrequencyHz(const ChirpParams& params, double duration_s, double t_s) {
  params.Validate();
  CheckPositive("duration_s", duration_s, "s");
  const double fraction = t_s / duration_s;
  if (params.logarithmic) {
    return params.f_start_hz * std::pow(params.f_end_hz / params.f_start_hz, fraction);
  }
  return params.f_start_hz + (params.f_end_hz - params.f_start_hz) * fraction;
}

RoadProfile GenerateChirpRoad(const ChirpParams& params, double duration_s, double dt_s) {
  params.Validate();
  const std::size_t count = RoadSampleCount(duration_s, dt_s);
  CheckBelowNyquist("chirp_road.f_start_hz / f_end_hz",
                    std::max(params.f_start_hz, params.f_end_hz), dt_s);
  RoadProfile road{dt_s, std::vector<double>(count)};
  const double ratio = params.f_end_hz / params.f_start_hz;
  const double log_ratio = std::log(ratio);
  const bool constant = std::abs(log_ratio) < 1e-12;
  for (std::size_t k = 0; k < count; ++k) {
    const double t_s = static_cast<double>(k) * dt_s;
    double cycles = 0.0;
    if (constant) {
      cycles = params.f_start_hz * t_s;
    } else if (params.logarithmic) {
      // ∫ f_s k^{t/T} dt = f_s T (k^{t/T} − 1) / ln k, expm1 keeps it accurate near t = 0
      cycles =
          params.f_start_hz * duration_s * std::expm1(log_ratio * t_s / duration_s) / log_ratio;
    } else {
      cycles = params.f_start_hz * t_s +
               0.5 * (params.f_end_hz - params.f_start_hz) * t_s * t_s / duration_s;
    }
    // fractional cycles keep the sine argument small late in long sweeps
    road.z0_m[k] = params.amplitude_m * std::sin(kTwoPi * (cycles - std::floor(cycles)));
  }
  return road;
}

// ---------------------------------------------------------------------------------------------
// bump

void BumpParams::Validate() const { ValidateParams(*this, "bump_road."); }

RoadProfile GenerateBumpRoad(const BumpParams& params, double duration_s, double dt_s) {
  params.Validate();
  const std::size_t count = RoadSampleCount(duration_s, dt_s);
  const double end_s = params.start_s + params.length_m / params.speed_m_per_s;
  if (end_s > duration_s) {
    std::ostringstream out;
    out << "bump_road: the bump ends at start_s + length_m / speed_m_per_s = " << end_s
        << " s, after duration_s = " << duration_s << " s";
    throw std::invalid_argument(out.str());
  }
  RoadProfile road{dt_s, std::vector<double>(count, 0.0)};
  for (std::size_t k = 0; k < count; ++k) {
    const double x_m = params.speed_m_per_s * (static_cast<double>(k) * dt_s - params.start_s);
    if (x_m >= 0.0 && x_m <= params.length_m) {
      road.z0_m[k] = 0.5 * params.height_m * (1.0 - std::cos(kTwoPi * x_m / params.length_m));
    }
  }
  return road;
}

// ---------------------------------------------------------------------------------------------
// CSV

RoadProfile ReadRoadCsv(const std::string& path, double dt_s, std::optional<double> speed_m_per_s) {
  std::istringstream file = io::OpenCsv(path);
  return ReadRoadCsv(file, path, dt_s, speed_m_per_s);
}

RoadProfile ReadRoadCsv(std::istream& file, const std::string& path, double dt_s,
                        std::optional<double> speed_m_per_s) {
  CheckPositive("dt_s", dt_s, "s");
  enum { kTime, kDistance, kZ };
  const io::CsvColumns csv =
      io::ReadCsvColumns(file, path, {{"time_s", false}, {"distance_m", false}, {"z0_m", true}}, false);
  if (!csv.present[kTime] && !csv.present[kDistance]) {
    std::string header;
    for (const auto& h : csv.header) header += (header.empty() ? "" : ",") + h;
    throw std::invalid_argument(io::CsvWhere(path, csv.header_line) +
                                ": header has neither column 'time_s' nor 'distance_m' (header: " +
                                io::Shorten(header, 400) + ")");
  }
  const bool by_time = csv.present[kTime];
  const std::string_view abscissa_name = by_time ? "time_s" : "distance_m";
  if (!by_time) {
    if (!speed_m_per_s) {
      throw std::invalid_argument(path + ": column 'distance_m' needs speed_m_per_s");
    }
    CheckPositive("speed_m_per_s", *speed_m_per_s, "m/s");
  }

  // the profile in time, which must increase
  const std::vector<double>& abscissa = csv.values[by_time ? kTime : kDistance];
  const std::vector<double>& z_m = csv.values[kZ];
  std::vector<double> t_s;
  t_s.reserve(abscissa.size());
  for (std::size_t r = 0; r < abscissa.size(); ++r) {
    const double t = by_time ? abscissa[r] : abscissa[r] / *speed_m_per_s;
    if (!t_s.empty() && !(t > t_s.back())) {
      std::ostringstream out;
      out << io::CsvWhere(path, csv.lines[r]) << ": " << abscissa_name << " " << abscissa[r]
          << " does not increase (previous row at line " << csv.lines[r - 1] << ")";
      throw std::invalid_argument(out.str());
    }
    t_s.push_back(t);
  }
  if (t_s.size() < 2) {
    throw std::invalid_argument(path + ": needs at least two data rows, found " +
                                std::to_string(t_s.size()));
  }

  // shift to t = 0 and resample linearly onto dt_s
  const double t_first_s = t_s.front();
  for (double& t : t_s) t -= t_first_s;
  const double span_s = t_s.back();
  // the resampled profile must fit in memory: 1e8 samples (10 000 s at dt 1e-4 s)
  constexpr double kMaxSamples = 1e8;
  if (!(span_s / dt_s < kMaxSamples)) {
    std::ostringstream out;
    out << "road CSV '" << path << "': the profile spans " << span_s << " s, "
        << span_s / dt_s << " samples at dt_s = " << dt_s << " s; at most " << kMaxSamples
        << " (shorten the file or use a larger time step)";
    throw std::invalid_argument(out.str());
  }
  const auto count = static_cast<std::size_t>(std::floor(span_s / dt_s * (1.0 + 1e-9))) + 1;
  RoadProfile road{dt_s, std::vector<double>(count)};
  std::size_t j = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const double t = std::min(static_cast<double>(k) * dt_s, span_s);
    while (j + 2 < t_s.size() && t_s[j + 1] < t) ++j;
    const double fraction = std::clamp((t - t_s[j]) / (t_s[j + 1] - t_s[j]), 0.0, 1.0);
    road.z0_m[k] = z_m[j] + fraction * (z_m[j + 1] - z_m[j]);
  }
  return road;
}

}  // namespace seatbench::scenarios
