#pragma once
// Several runs' plants stepped in lockstep (SimulateBatch, bench/engine/simulation.cpp): the
// 3-DOF plant with the tanh damper at its held voltage or the Bouc–Wen damper with its three
// states (n = 2), or a force command, RK4 at dt_plant,
// the skyhook reference's exact step and e1, in SIMD lanes — the states and every parameter
// in structure-of-arrays rows, one lane per run. The control law, the actuation and the log
// stay with each run, at the control rate.
//
// Each lane does the same IEEE operations in the same order as the scalar loop
// (DirectPath<TanhPlantDamper> or DirectPath<BoucWenPlantDamper> through
// QuarterSeatModel::Derivative, damper::Tanh with its ExpNegative or damper::BoucWenDamper,
// plant::Rk4Step with a Bouc–Wen step's subdivision; ReferenceStepper::Discrete::Apply), and nothing is compiled
// with fused multiply-add. A batched run is therefore bitwise the run Simulate gives: it
// depends on nothing but its own run, not on the other lanes, the instruction set (SSE2, AVX2, AVX-512) or
// the thread (tests/bench/engine/batch_test.cpp).
#include <string_view>

namespace seatbench::bench::batch {

// runs per batch (at most): one vector of 16 doubles, 2 AVX-512 registers (4 AVX2, 8 SSE2). The
// compiler interleaves the registers' instructions, so a batch runs that many independent
// dependency chains (measured: 16 lanes took 0.71× the time of 8 per run, 32 no less than 16)
inline constexpr int kLanes = 16;

// one batch's plants: a row of kLanes doubles per quantity. Lanes beyond the batch's runs, up
// to its kernel's width (LanesFor), hold a copy of a running lane (their results are not read)
struct alignas(64) Lanes {
  using Row = double[kLanes];
  // the plant (constant over a run)
  alignas(64) Row c_s, k_s, c_v, k_v, k_t, inv_m_t;
  // the end stops (plant/end_stop.hpp), when the batch has them
  alignas(64) Row stop_free, stop_k, stop_k3, stop_c, stop_ramp;
  // held over a control period: the mass matrix's inverse (seat row, coupling, body row)
  alignas(64) Row ss, sv, vv;
  // the tanh damper at the held voltage (eq. 7 without its inertia part; lambda1_sign is
  // λ1·sgn ẍ of the sample)
  alignas(64) Row offset, k_d, c_po, f_y, lambda1_sign, lambda2;
  // the Bouc–Wen damper (damper::BoucWenParams; z_sat its SaturationZ) and its held command
  alignas(64) Row bw_c0a, bw_c0b, bw_k0, bw_c1a, bw_c1b, bw_k1, bw_x0, bw_alpha_a, bw_alpha_b, bw_gamma,
      bw_beta, bw_a, bw_n, bw_eta, bw_z_sat, bw_phi;
  // 1: the damper acts; 0: the force command `force` (0 where clip = 1 and it would feed
  // energy into the stroke)
  alignas(64) Row drives, force, clip;
  // the reference's exact step for the held skyhook coefficient (ReferenceStepper::Discrete:
  // Φ row-major, Γ0, Γ1)
  alignas(64) Row ref_phi[36], ref_gamma0[6], ref_gamma1[6];
  // the states: plant [z_s, ż_s, z_v, ż_v, z_t, ż_t] and a Bouc–Wen damper's [z, y, u],
  // reference (the plant's order), e1
  alignas(64) Row x[9], zr[6], e1;
  // out: the RK4 steps each lane took over the period (parts of a split step counted)
  alignas(64) Row rk4_steps;
};

// one control period of the batch
struct Period {
  const double* road[kLanes];  // each lane's base input at the period's plant steps 0 … sub
  int runs;                    // lanes in use (1 … kLanes)
  int sub;                     // plant steps in the period
  double dt_s;                 // plant step
  bool end_stops;
  bool platform;               // base input is the platform acceleration (plant::Base::kPlatform)
  bool bouc_wen;               // the plant damper: Bouc–Wen (else tanh)
};

// a kernel: integrates one period of every lane in use
using IntegrateFn = void (*)(Lanes&, const Period&);
// tanh of n values the way the kernel's damper force takes it (for tests)
using TanhFn = void (*)(const double* y, double* out, int n);

// the lanes a batch of `runs` runs is integrated over: 4, 8 or kLanes (a narrower kernel for a
// small batch, so that it does not pay for 16 lanes; every lane's result is the same bits in any
// width)
inline constexpr int LanesFor(int runs) { return runs <= 4 ? 4 : runs <= 8 ? 8 : kLanes; }

struct Kernel {
  std::string_view name;  // "avx512", "avx2", "sse2"
  int width;              // doubles per register
  IntegrateFn integrate4, integrate8, integrate;  // over the first 4, 8 or all kLanes lanes
  TanhFn tanh;
  // the kernel for LanesFor(runs) lanes
  IntegrateFn For(int runs) const {
    const int lanes = LanesFor(runs);
    return lanes == 4 ? integrate4 : lanes == 8 ? integrate8 : integrate;
  }
};

// the widest kernel this CPU runs; `name` picks one ("avx512", "avx2", "sse2"; throws
// std::invalid_argument for another name or one this CPU cannot run)
const Kernel& SelectKernel(std::string_view name = {});

// each instruction set's kernels, in its own translation unit compiled for it (CMake)
extern const Kernel kSse2Kernel, kAvx2Kernel, kAvx512Kernel;

}  // namespace seatbench::bench::batch
