#pragma once
// Parameters of the 3-DOF quarter-vehicle-seat model (docs/model.md §2, §10) and of the
// approximate skyhook reference model (docs/model.md §4, eq. 8–9).
#include "plant/parameter.hpp"

namespace seatbench::plant {

// masses, springs and dampers of eq. 5; Table 2 is missing from the paper, so the
// defaults are Assumed from common 3-DOF seat/quarter-car literature (docs/model.md §10)
struct PlantParams {
  double m_s_kg = 80.0;
  double k_s_n_per_m = 10000.0;
  double c_s_n_s_per_m = 500.0;
  double m_v_kg = 320.0;
  double k_v_n_per_m = 18000.0;
  double c_v_n_s_per_m = 1000.0;
  double m_t_kg = 40.0;
  double k_t_n_per_m = 200000.0;

  template <class V>
  void VisitFields(V& v) {
    constexpr auto A = Provenance::kAssumed;
    v("m_s_kg", m_s_kg, FieldMeta{.unit = "kg", .provenance = A, .min = 0.0, .max = kInf, .min_open = true, .doc = "seat mass incl. occupant"});
    v("k_s_n_per_m", k_s_n_per_m, FieldMeta{.unit = "N/m", .provenance = A, .min = 0.0, .max = kInf, .doc = "seat spring"});
    v("c_s_n_s_per_m", c_s_n_s_per_m,
      FieldMeta{.unit = "N*s/m", .provenance = A, .min = 0.0, .max = kInf, .doc = "seat passive damper"});
    v("m_v_kg", m_v_kg, FieldMeta{.unit = "kg", .provenance = A, .min = 0.0, .max = kInf, .min_open = true, .doc = "quarter body mass"});
    v("k_v_n_per_m", k_v_n_per_m,
      FieldMeta{.unit = "N/m", .provenance = A, .min = 0.0, .max = kInf, .min_open = true, .doc = "primary suspension spring"});
    v("c_v_n_s_per_m", c_v_n_s_per_m,
      FieldMeta{.unit = "N*s/m", .provenance = A, .min = 0.0, .max = kInf, .doc = "primary suspension damper"});
    v("m_t_kg", m_t_kg, FieldMeta{.unit = "kg", .provenance = A, .min = 0.0, .max = kInf, .min_open = true, .doc = "unsprung (tyre) mass"});
    v("k_t_n_per_m", k_t_n_per_m, FieldMeta{.unit = "N/m", .provenance = A, .min = 0.0, .max = kInf, .min_open = true, .doc = "tyre stiffness"});
  }

  // throws std::invalid_argument naming the field, its value and the allowed range
  void Validate() const;
};

// the skyhook damper of the reference model (eq. 8–9)
struct ReferenceParams {
  double c_sky_n_s_per_m = 2000.0;

  template <class V>
  void VisitFields(V& v) {
    v("c_sky_n_s_per_m", c_sky_n_s_per_m,
      FieldMeta{.unit = "N*s/m",
                .provenance = Provenance::kAssumed,
                .min = 0.0,
                .max = kInf,
                .doc = "skyhook damping of the reference model"});
  }

  void Validate() const;
};

}  // namespace seatbench::plant
