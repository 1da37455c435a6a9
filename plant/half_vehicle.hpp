#pragma once
// Half-vehicle mass distribution (paper eq. 1–4): the body of mass m and pitch radius
// of gyration ρ_y is replaced by front, rear and contact masses on a massless rod
//   m_q = m ρ_y² / (l1 (l1 + l2)),  m_h = m ρ_y² / (l2 (l1 + l2)),  m_c = m (1 − ρ_y²/(l1 l2)),
// with the sprung mass distribution coefficient ε = ρ_y² / (l1 l2). For ε = 1, m_c = 0
// and front and rear decouple into the quarter models used by the plant.
// m_q and m_h are Derived from eq. 1–3 (m_q l1 = m_h l2, m_q l1² + m_h l2² = m ρ_y²); the
// printed eq. 4 swaps l1 and l2, which breaks both conditions unless l1 = l2.
#include "plant/parameter.hpp"

namespace seatbench::plant {

struct HalfVehicleParams {
  double m_kg = 1200.0;
  double rho_y_m = 1.2;
  double l1_m = 1.2;
  double l2_m = 1.2;

  template <class V>
  void VisitFields(V& v) {
    constexpr auto A = Provenance::kAssumed;
    v("m_kg", m_kg, FieldMeta{.unit = "kg", .provenance = A, .min = 0.0, .max = kInf, .min_open = true, .doc = "body mass"});
    v("rho_y_m", rho_y_m, FieldMeta{.unit = "m", .provenance = A, .min = 0.0, .max = kInf, .min_open = true, .doc = "pitch radius of gyration"});
    v("l1_m", l1_m, FieldMeta{.unit = "m", .provenance = A, .min = 0.0, .max = kInf, .min_open = true, .doc = "centre of mass to front axle"});
    v("l2_m", l2_m, FieldMeta{.unit = "m", .provenance = A, .min = 0.0, .max = kInf, .min_open = true, .doc = "centre of mass to rear axle"});
  }
  void Validate() const;
};

struct MassDistribution {
  double m_q_kg;     // front axle
  double m_h_kg;     // rear axle
  double m_c_kg;     // contact mass at the centre of mass (may be negative for ε > 1)
  double epsilon;    // ρ_y² / (l1 l2)
};

// eq. 4 (validates the parameters)
MassDistribution DistributeMass(const HalfVehicleParams& params);

}  // namespace seatbench::plant
