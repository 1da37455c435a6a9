#pragma once
// What drives the seat suspension from below.
//   kTyreOnRoad — the 3-DOF vehicle of eq. 5: the tyre rolls on a road of height z0 (m).
//   kPlatform   — a seat test rig (ISO 7096, docs/model.md §12.3): the seat on a platform whose
//                 acceleration a_p (m/s²) is prescribed; no body, no tyre. In the 6-state
//                 vector z_v, ż_v are the platform's displacement and velocity (integrated
//                 from a_p with the seat) and z_t, ż_t stay 0.
namespace seatbench::plant {

enum class Base { kTyreOnRoad, kPlatform };

}  // namespace seatbench::plant
