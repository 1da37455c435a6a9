#pragma once
// Road excitation z0(t) for the seat-suspension plant (docs/model.md §7).
//
// Every generator returns a `RoadProfile` sampled at a fixed step before the simulation loop
// starts (DESIGN.md: excitation is generated before the loop). The plant runs at 1e-4 s and
// interpolates linearly between samples for the RK4 mid-stages.
#include <array>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "plant/base.hpp"
#include "plant/parameter.hpp"

namespace seatbench::scenarios {

/// Road displacement z0 in m, sampled at t_k = k·dt_s for k = 0 … z0_m.size() − 1; for a
/// seat test rig (base kPlatform, scenarios/iso7096.hpp) z0_m holds the platform acceleration
/// a_p in m/s² instead, and the plant runs as the seat on the platform (plant/base.hpp).
struct RoadProfile {
  double dt_s = 0.0;
  std::vector<double> z0_m;
  plant::Base base = plant::Base::kTyreOnRoad;

  /// Time of the last sample, (size − 1)·dt_s, in s (0 for an empty profile).
  double DurationS() const noexcept;

  /// z0 at t_s by linear interpolation between samples, held at the first/last sample outside
  /// [0, DurationS()]. Allocation-free; for use inside the simulation loop.
  double At(double t_s) const noexcept;
};

/// Number of samples that cover [0, duration_s] at step dt_s: ceil(duration_s/dt_s) + 1, with a
/// relative slack of 1e-9 so that 50 s at 1e-4 s gives exactly 500 001 samples. Throws
/// std::invalid_argument naming `duration_s` or `dt_s` when either is not finite and positive,
/// or when more than 2^31 samples would be needed.
std::size_t RoadSampleCount(double duration_s, double dt_s);

// ---------------------------------------------------------------------------------------------
// paper random road (docs/model.md §7.1)

/// Random road of the paper's simulation (Sec. 5): first-order filtered white noise in time,
///   ż0 = −2π f0 z0 + 2π n0 √(G_q(n0) v) · w(t),   f0 = n_low · v,
/// w white noise of two-sided intensity q. q = 1 reproduces the text (the default, docs/model.md §7.1); the
/// one-sided spatial PSD is then 2 q G_q n0² / (n² + n_low²), i.e. q = ½ is ISO-consistent.
struct PaperRoadParams {
  double speed_m_per_s = 20.0;
  double n0_per_m = 0.1;
  double gq_n0_m3 = 3.2e-5;
  double n_low_per_m = 0.011;
  double intensity_q = 1.0;

  /// Field table: name, value, unit, provenance, range, description.
  template <class V>
  void VisitFields(V& v) {
    using enum plant::Provenance;
    v("speed_m_per_s", speed_m_per_s,
      plant::FieldMeta{.unit = "m/s", .provenance = kPaper, .min = 0.0, .max = 200.0, .min_open = true, .doc = "vehicle speed v"});
    v("n0_per_m", n0_per_m,
      plant::FieldMeta{.unit = "1/m",
                       .provenance = kPaper,
                       .min = 0.0,
                       .max = 10.0,
                       .min_open = true,
                       .doc = "reference spatial frequency n0 of G_q"});
    v("gq_n0_m3", gq_n0_m3,
      plant::FieldMeta{.unit = "m^3", .provenance = kPaper, .min = 0.0, .max = 1.0, .min_open = true, .doc = "road roughness coefficient G_q(n0)"});
    v("n_low_per_m", n_low_per_m,
      plant::FieldMeta{.unit = "1/m",
                       .provenance = kPaper,
                       .min = 0.0,
                       .max = 10.0,
                       .min_open = true,
                       .doc = "lower cut-off spatial frequency: f0 = n_low * v (paper: 0.011 v Hz)"});
    v("intensity_q", intensity_q,
      plant::FieldMeta{.unit = "",
                       .provenance = kAssumed,
                       .min = 0.0,
                       .max = 1e3,
                       .min_open = true,
                       .doc = "two-sided intensity of w(t) (1: as printed; 0.5: ISO-consistent)"});
  }

  /// Throws std::invalid_argument naming the field ("paper_road.speed_m_per_s = -1 is outside
  /// ...") when a field is out of range, or when n_low_per_m >= n0_per_m.
  void Validate() const;
};

/// Stationary standard deviation of the paper road in m: √(π q n0² G_q v / f0), f0 = n_low v
/// (9.56 mm with the defaults).
double PaperRoadStationaryStd(const PaperRoadParams& params);

/// Exact Ornstein–Uhlenbeck discretisation of the paper road, a = 2π f0, b = 2π n0 √(G_q v):
///   z[k+1] = e^{−a dt} z[k] + b √(q (1 − e^{−2a dt}) / (2a)) · ξ_k,   ξ_k ~ N(0, 1) (Box–Muller),
/// exact for any dt_s. z[0] = σ ξ_0 is drawn from the stationary distribution N(0, σ²),
/// σ = PaperRoadStationaryStd(params), so the road is stationary from t = 0 (no start-up
/// transient to discard). Samples cover [0, duration_s] (RoadSampleCount). Validates `params`.
RoadProfile GeneratePaperRoad(const PaperRoadParams& params, double duration_s, double dt_s,
                              std::uint64_t seed);

// ---------------------------------------------------------------------------------------------
// sine (docs/model.md §7.3, HIL bench input)

/// Harmonic road z0 = A sin(2π f t); the defaults are the paper's HIL input 0.03 sin(4π t) m.
struct SineRoadParams {
  double amplitude_m = 0.03;
  double frequency_hz = 2.0;

  /// Field table: name, value, unit, provenance, range, description.
  template <class V>
  void VisitFields(V& v) {
    using enum plant::Provenance;
    v("amplitude_m", amplitude_m,
      plant::FieldMeta{.unit = "m", .provenance = kPaper, .min = 0.0, .max = 1.0, .doc = "displacement amplitude A"});
    v("frequency_hz", frequency_hz,
      plant::FieldMeta{.unit = "Hz", .provenance = kPaper, .min = 0.0, .max = 1e3, .min_open = true, .doc = "frequency f (4π rad/s = 2 Hz)"});
  }

  /// Throws std::invalid_argument naming the out-of-range field ("sine_road.").
  void Validate() const;
};

/// z0[k] = A sin(2π f k dt_s), k = 0 … RoadSampleCount(duration_s, dt_s) − 1. Throws
/// std::invalid_argument when f is not below the Nyquist frequency 1/(2 dt_s).
RoadProfile GenerateSineRoad(const SineRoadParams& params, double duration_s, double dt_s);

// ---------------------------------------------------------------------------------------------
// ISO 8608 roads (docs/model.md §7.2)

/// ISO 8608 road class; the class value is the geometric mean of its G_d(n0) band.
enum class IsoClass { kA, kB, kC, kD, kE, kF, kG, kH };

/// ISO 8608 reference spatial frequency n0, cycle/m.
inline constexpr double kIsoN0CyclePerM = 0.1;

/// ISO 8608 waviness w: G_d(n) = G_d(n0) (n/n0)^−w.
inline constexpr double kIsoWaviness = 2.0;

/// Geometric mean G_d(n0) of an ISO 8608 class in m³ (one-sided displacement PSD per cycle/m):
/// A 16e-6, B 64e-6, C 256e-6, D 1024e-6, E 4096e-6, F 16384e-6, G 65536e-6, H 262144e-6.
double IsoClassGd(IsoClass iso_class);

/// ISO 8608 one-sided displacement PSD G_d(n0) (n/n0)^−2 in m³ at n_cycle_per_m (> 0).
double IsoDisplacementPsdM3(IsoClass iso_class, double n_cycle_per_m);

/// ISO 8608 road at constant speed, x = v t. `n_high_cycle_per_m`, `harmonic_count` and
/// `log_spacing` concern the harmonic generator only; `n_low_cycle_per_m` is the lower band edge
/// of the harmonics and the cut-off of the filtered-noise generator.
struct IsoRoadParams {
  IsoClass iso_class = IsoClass::kC;
  double speed_m_per_s = 20.0;
  double n_low_cycle_per_m = 0.011;
  double n_high_cycle_per_m = 2.83;
  int harmonic_count = 200;
  bool log_spacing = true;

  /// Field table: name, value, unit, provenance, range, description.
  template <class V>
  void VisitFields(V& v) {
    using enum plant::Provenance;
    v("iso_class", iso_class,
      plant::FieldMeta{.unit = "",
                       .provenance = kAssumed,
                       .min = -plant::kInf,
                       .max = plant::kInf,
                       .doc = "ISO 8608 class A-H (geometric-mean G_d(n0))"});
    v("speed_m_per_s", speed_m_per_s,
      plant::FieldMeta{.unit = "m/s", .provenance = kAssumed, .min = 0.0, .max = 200.0, .min_open = true, .doc = "vehicle speed v"});
    v("n_low_cycle_per_m", n_low_cycle_per_m,
      plant::FieldMeta{
          .unit = "cycle/m",
          .provenance = kAssumed,
          .min = 0.0,
          .max = 10.0,
          .min_open = true,
          .doc = "low spatial-frequency cut-off (filtered noise) / lowest harmonic band edge"});
    v("n_high_cycle_per_m", n_high_cycle_per_m,
      plant::FieldMeta{.unit = "cycle/m", .provenance = kAssumed, .min = 0.0, .max = 100.0, .min_open = true, .doc = "highest harmonic band edge"});
    v("harmonic_count", harmonic_count,
      plant::FieldMeta{.unit = "",
                       .provenance = kAssumed,
                       .min = 1.0,
                       .max = 100000.0,
                       .doc = "number of harmonics of the superposition generator"});
    v("log_spacing", log_spacing,
      plant::FieldMeta{.unit = "",
                       .provenance = kAssumed,
                       .min = -plant::kInf,
                       .max = plant::kInf,
                       .doc = "harmonics log-spaced (true) or linearly spaced (false)"});
  }

  /// Throws std::invalid_argument naming the out-of-range field ("iso_road."), or when
  /// n_low_cycle_per_m >= n_high_cycle_per_m.
  void Validate() const;
};

/// Stationary standard deviation of GenerateIsoRoadFilteredNoise in m: √(π n0² G_d / (2 n_low)),
/// independent of speed (19.1 mm for class C with n_low = 0.011 cycle/m).
double IsoRoadFilteredNoiseStd(const IsoRoadParams& params);

/// ISO road as first-order filtered white noise: the OU formulas of GeneratePaperRoad with
/// G_q → G_d(n0), f0 = n_low v and q = ½:
///   ż0 = −2π n_low v z0 + 2π n0 √(G_d v) · w(t),   w of two-sided intensity ½.
/// Its one-sided temporal PSD is G_d v n0² / ((n_low v)² + f²); with f = n v and G(n) = v G(f)
/// the one-sided spatial PSD is G(n) = G_d n0² / (n² + n_low²) for every speed. Above the
/// cut-off this is G_d (n/n0)^−2 (the −2 slope: the filter's 1/(1 + (f/f0)²) roll-off scales
/// with v in both f and f0), e.g. −0.05 dB at n0 and −0.2 dB at 0.05 cycle/m; below n_low it
/// levels off so the variance π n0² G_d / (2 n_low) stays finite. q = ½ (not the paper's 1) is
/// what makes the one-sided PSD equal the class level. Exact for any dt_s; z[0] is drawn from
/// the stationary distribution. Validates `params`.
RoadProfile GenerateIsoRoadFilteredNoise(const IsoRoadParams& params, double duration_s,
                                         double dt_s, std::uint64_t seed);

/// Spatial frequencies n_i (cycle/m) and band widths Δn_i of the harmonic generator, i = 0 … N−1.
/// log_spacing: band edges e_j = n_low r^j, r = (n_high/n_low)^{1/N}, n_i = √(e_i e_{i+1}) (the
///   geometric centre), Δn_i = e_{i+1} − e_i = n_i (√r − 1/√r). With waviness 2 the sum
///   Σ G_d(n_i) Δn_i equals ∫ G_d dn over [n_low, n_high] exactly.
/// linear: Δn = (n_high − n_low)/N, n_i = n_low + (i + ½) Δn (the midpoint rule: it misses part
///   of the steep low end, Σ G_d Δn = 0.90 ∫ G_d dn with the defaults, and the profile repeats
///   up to a common phase shift every 1/Δn = 71 m).
struct IsoHarmonicGrid {
  std::vector<double> n_cycle_per_m;
  std::vector<double> dn_cycle_per_m;
};

/// The harmonic grid of `params` (see IsoHarmonicGrid). Validates `params`.
IsoHarmonicGrid MakeIsoHarmonicGrid(const IsoRoadParams& params);

/// Variance of GenerateIsoRoadHarmonic in m² over a long record: Σ G_d(n_i) Δn_i.
double IsoRoadHarmonicVariance(const IsoRoadParams& params);

/// ISO road as a harmonic superposition (docs/model.md §7.2):
///   z0(t) = Σ_i √(2 G_d(n_i) Δn_i) cos(2π n_i x + φ_i),   x = v t,
/// n_i, Δn_i from MakeIsoHarmonicGrid, φ_i = Rng(seed).Uniform(0, 2π) drawn in order of i.
/// Evaluated by rotating phasors: each harmonic's complex amplitude is multiplied by
/// e^{i 2π n_i v dt_s} per sample and re-synchronised from cos/sin of the exact phase every 1024
/// samples, so the rounding error stays ~1e-13 relative at ~N complex products per sample.
/// Throws std::invalid_argument when n_high v is not below the Nyquist frequency 1/(2 dt_s).
RoadProfile GenerateIsoRoadHarmonic(const IsoRoadParams& params, double duration_s, double dt_s,
                                    std::uint64_t seed);

// ---------------------------------------------------------------------------------------------
// chirp (docs/model.md §7.3, transmissibility)

/// Swept sine z0 = A sin(θ(t)) from f_start to f_end over the profile duration T.
/// logarithmic: f(t) = f_s (f_e/f_s)^{t/T}; linear: f(t) = f_s + (f_e − f_s) t/T.
struct ChirpParams {
  double amplitude_m = 0.01;
  double f_start_hz = 0.5;
  double f_end_hz = 20.0;
  bool logarithmic = true;

  /// Field table: name, value, unit, provenance, range, description.
  template <class V>
  void VisitFields(V& v) {
    using enum plant::Provenance;
    v("amplitude_m", amplitude_m,
      plant::FieldMeta{.unit = "m", .provenance = kAssumed, .min = 0.0, .max = 1.0, .doc = "displacement amplitude A"});
    v("f_start_hz", f_start_hz,
      plant::FieldMeta{.unit = "Hz", .provenance = kAssumed, .min = 0.0, .max = 1e3, .min_open = true, .doc = "frequency at t = 0"});
    v("f_end_hz", f_end_hz,
      plant::FieldMeta{.unit = "Hz", .provenance = kAssumed, .min = 0.0, .max = 1e3, .min_open = true, .doc = "frequency at t = duration"});
    v("logarithmic", logarithmic,
      plant::FieldMeta{.unit = "",
                       .provenance = kAssumed,
                       .min = -plant::kInf,
                       .max = plant::kInf,
                       .doc = "exponential sweep (true) or linear sweep (false)"});
  }

  /// Throws std::invalid_argument naming the out-of-range field ("chirp_road.").
  void Validate() const;
};

/// Instantaneous frequency f(t) = θ'(t)/(2π) in Hz of the chirp over [0, duration_s] (formula in
/// ChirpParams; not clamped outside the interval).
double ChirpInstantaneousFrequencyHz(const ChirpParams& params, double duration_s, double t_s);

/// z0[k] = A sin(θ(k dt_s)), with θ(t) = 2π (f_s t + (f_e − f_s) t² / (2T)) (linear) or
/// θ(t) = 2π f_s T (k^{t/T} − 1) / ln k, k = f_e/f_s (logarithmic; 2π f_s t when k = 1).
/// θ(0) = 0. Throws std::invalid_argument when max(f_s, f_e) is not below 1/(2 dt_s).
RoadProfile GenerateChirpRoad(const ChirpParams& params, double duration_s, double dt_s);

// ---------------------------------------------------------------------------------------------
// single bump (docs/model.md §7.3, transient)

/// One cosine bump driven over at constant speed, starting at start_s:
///   z0 = h/2 (1 − cos(2π x/L)) for 0 ≤ x = v (t − start_s) ≤ L, else 0,
/// peak h at x = L/2, non-zero for L/v seconds. A negative height gives a pothole.
struct BumpParams {
  double height_m = 0.05;
  double length_m = 1.0;
  double speed_m_per_s = 5.0;
  double start_s = 1.0;

  /// Field table: name, value, unit, provenance, range, description.
  template <class V>
  void VisitFields(V& v) {
    using enum plant::Provenance;
    v("height_m", height_m,
      plant::FieldMeta{.unit = "m", .provenance = kAssumed, .min = -1.0, .max = 1.0, .doc = "bump height h (< 0: pothole)"});
    v("length_m", length_m,
      plant::FieldMeta{.unit = "m", .provenance = kAssumed, .min = 0.0, .max = 1e3, .min_open = true, .doc = "bump length L along the road"});
    v("speed_m_per_s", speed_m_per_s,
      plant::FieldMeta{.unit = "m/s", .provenance = kAssumed, .min = 0.0, .max = 200.0, .min_open = true, .doc = "vehicle speed v"});
    v("start_s", start_s,
      plant::FieldMeta{.unit = "s",
                       .provenance = kAssumed,
                       .min = 0.0,
                       .max = plant::kInf,
                       .doc = "time at which the tyre reaches the bump"});
  }

  /// Throws std::invalid_argument naming the out-of-range field ("bump_road.").
  void Validate() const;
};

/// Samples the bump of `params` over [0, duration_s]. Throws std::invalid_argument when the bump
/// does not end within the duration (start_s + L/v > duration_s).
RoadProfile GenerateBumpRoad(const BumpParams& params, double duration_s, double dt_s);

// ---------------------------------------------------------------------------------------------
// measured or external profiles

/// Reads a road profile from CSV and resamples it linearly onto dt_s.
/// The first non-empty line not starting with '#' is the header; it must name `z0_m` and either
/// `time_s` (used when present) or `distance_m` (then speed_m_per_s is required; t = x / v).
/// Other columns are ignored; blank and '#' lines are skipped. Times (or distances) must be
/// strictly increasing; the profile is shifted to start at t = 0 and covers
/// [0, t_last − t_first]. Throws std::runtime_error when the file cannot be opened, and
/// std::invalid_argument naming the file, line and column for a missing column, a non-numeric
/// or non-finite value, a short row, a non-increasing time, fewer than two data rows or a
/// profile of more than 1e8 samples at dt_s.
RoadProfile ReadRoadCsv(const std::string& path, double dt_s, std::optional<double> speed_m_per_s);
/// The same from a stream (only std::invalid_argument); `source` names it in messages.
RoadProfile ReadRoadCsv(std::istream& in, const std::string& source, double dt_s,
                        std::optional<double> speed_m_per_s);

}  // namespace seatbench::scenarios

namespace seatbench::plant {

/// ISO 8608 class names "A" … "H".
template <>
struct EnumNames<scenarios::IsoClass> {
  static constexpr std::array<std::pair<scenarios::IsoClass, std::string_view>, 8> kTable{{
      {scenarios::IsoClass::kA, "A"},
      {scenarios::IsoClass::kB, "B"},
      {scenarios::IsoClass::kC, "C"},
      {scenarios::IsoClass::kD, "D"},
      {scenarios::IsoClass::kE, "E"},
      {scenarios::IsoClass::kF, "F"},
      {scenarios::IsoClass::kG, "G"},
      {scenarios::IsoClass::kH, "H"},
  }};
};

}  // namespace seatbench::plant
