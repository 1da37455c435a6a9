#pragma once
// The batch kernel for W lanes (batch_kernel.hpp) in GCC/Clang vector extensions, as one class
// template: batch_kernel_{sse2,avx2,avx512}.cpp each instantiate it with W = 4, 8 and kLanes and a Tag
// of their own (an unnamed-namespace type), so that every function here — compiled for that
// translation unit's instruction set — has internal linkage and the linker cannot hand one
// instruction set's copy to another. Compiled with -ffp-contract=off (no fused multiply-add:
// the scalar loop's roundings).
#include "bench/engine/batch_kernel.hpp"
#include "damper/tanh.hpp"

namespace seatbench::bench::batch::detail {

template <int W, class Tag>
struct Kernel {
  typedef double D __attribute__((vector_size(8 * W)));
  typedef unsigned long long U __attribute__((vector_size(8 * W)));
  typedef long long M __attribute__((vector_size(8 * W)));  // a comparison: each lane all ones or 0

  static D Splat(double v) { return D{} + v; }
  static D Load(const double* p) {
    D v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
  }
  static void Store(double* p, D v) { __builtin_memcpy(p, &v, sizeof v); }
  // m ? a : b, lane by lane
  static D Select(M m, D a, D b) { return (D)(((U)m & (U)a) | (~(U)m & (U)b)); }

  // damper::Tanh lane by lane: the same operations (ExpNegative on the vector), the branch
  // beyond |y| = 19 a selection
  static constexpr unsigned long long kSignBit = 0x8000000000000000ULL;

  static D Tanh(D y) {
    const U sign = (U)y & kSignBit;
    const D a = (D)((U)y & ~kSignBit);
    // beyond 19 the result is ±1 whatever exp gives: clamped into ExpNegative's domain
    // (a NaN stays NaN: the comparison is false)
    const D e = damper::ExpNegative<D, U, Tag>(-2.0 * Select(a > 19.5, Splat(19.5), a));
    const D t = Select(a > 19.0, Splat(1.0), (1.0 - e) / (1.0 + e));
    return (D)((U)t | sign);
  }

  // a batch's parameters and held values, loaded once per period
  struct Group {
    explicit Group(const Lanes& l)
        : c_s(Load(l.c_s)),
          k_s(Load(l.k_s)),
          c_v(Load(l.c_v)),
          k_v(Load(l.k_v)),
          k_t(Load(l.k_t)),
          inv_m_t(Load(l.inv_m_t)),
          stop_free(Load(l.stop_free)),
          stop_k(Load(l.stop_k)),
          stop_k3(Load(l.stop_k3)),
          stop_c(Load(l.stop_c)),
          stop_ramp(Load(l.stop_ramp)),
          ss(Load(l.ss)),
          sv(Load(l.sv)),
          vv(Load(l.vv)),
          offset(Load(l.offset)),
          k_d(Load(l.k_d)),
          c_po(Load(l.c_po)),
          f_y(Load(l.f_y)),
          lambda1_sign(Load(l.lambda1_sign)),
          lambda2(Load(l.lambda2)),
          force(Load(l.force)),
          bw_c0a(Load(l.bw_c0a)),
          bw_c0b(Load(l.bw_c0b)),
          bw_k0(Load(l.bw_k0)),
          bw_c1a(Load(l.bw_c1a)),
          bw_c1b(Load(l.bw_c1b)),
          bw_k1(Load(l.bw_k1)),
          bw_x0(Load(l.bw_x0)),
          bw_alpha_a(Load(l.bw_alpha_a)),
          bw_alpha_b(Load(l.bw_alpha_b)),
          bw_gamma(Load(l.bw_gamma)),
          bw_beta(Load(l.bw_beta)),
          bw_a(Load(l.bw_a)),
          bw_n(Load(l.bw_n)),
          bw_eta(Load(l.bw_eta)),
          bw_z_sat(Load(l.bw_z_sat)),
          bw_phi(Load(l.bw_phi)),
          drives(Load(l.drives) > 0.5),
          clip(Load(l.clip) > 0.5) {}

    // plant/end_stop.hpp EndStopForce
    D EndStopForce(D x, D xd) const {
      const M negative = x < 0.0;
      const D delta = Select(negative, -x, x) - stop_free;
      const D sign = Select(negative, Splat(-1.0), Splat(1.0));
      const D ramp = Select(delta < stop_ramp, delta / stop_ramp, Splat(1.0));
      const D push = (stop_k * delta + stop_k3 * delta * delta * delta) + stop_c * ramp * sign * xd;
      return Select(delta <= 0.0, D{}, Select(push > 0.0, sign * push, D{}));
    }

    // damper::BoucWenDamper at field state u (n = 2): Alpha, c0 + c1 and InternalVelocity ẏ
    D BwAlpha(D u) const { return bw_alpha_a + bw_alpha_b * u; }
    D BwDamping(D u) const { return bw_c0a + bw_c1a + (bw_c0b + bw_c1b) * u; }
    D BwInternalVelocity(const D* s, D u, D x, D xd) const {
      const D c0 = bw_c0a + bw_c0b * u;
      const D c1 = bw_c1a + bw_c1b * u;
      return (BwAlpha(u) * s[0] + c0 * xd + bw_k0 * (x - s[1])) / (c0 + c1);
    }
    // BoucWenPlantDamper::Subdivisions: the parts of a plant step of dt (1 where the damper
    // is not driven), as a double
    D BwParts(const D* z, double dt) const {
      const D x = z[0] - z[2];
      const D xd = z[1] - z[3];
      const D* s = z + 6;
      const D u = Select(s[2] < 0.0, D{}, s[2]);
      const D rel = (D)((U)(xd - BwInternalVelocity(s, u, x, xd)) & ~kSignBit);
      const D az = (D)((U)s[0] & ~kSignBit);
      const D zb = Select(az < bw_z_sat, bw_z_sat, az);
      const D zn1 = zb;
      const D gb = bw_gamma + bw_beta;
      const D c = BwDamping(u);
      const D hysteretic = bw_n * gb * rel * zn1 + (bw_a + gb * zn1 * zb) * BwAlpha(u) / c + bw_k0 / c;
      const D rate = Select(hysteretic < bw_eta, bw_eta, hysteretic);
      double up[W];
      Store(up, dt * rate);
      for (double& v : up) v = __builtin_ceil(v);
      const D parts = Load(up);
      const D capped = Select(1e4 < parts, Splat(1e4), parts);
      return Select(drives & (parts > 1.0), capped, Splat(1.0));
    }

    // QuarterSeatModel::Derivative with DirectPath's forces (the damper at the held voltage,
    // or the force command) and the held mass inverse; with the Bouc–Wen plant damper its
    // three states in z[6..8] (held where the damper is not driven)
    void Derivative(const D* z, D input, const Period& p, D* d) const {
      const D x = z[0] - z[2];
      const D xd = z[1] - z[3];
      D damper;
      if (p.bouc_wen) {
        const D* s = z + 6;
        const D u = s[2];
        const D ydot = BwInternalVelocity(s, u, x, xd);
        damper = (bw_c1a + bw_c1b * u) * ydot + bw_k1 * (x - bw_x0);
        const D rel = xd - ydot;
        const D az = (D)((U)s[0] & ~kSignBit);
        const D abs_rel = (D)((U)rel & ~kSignBit);
        const D zn1 = az;
        const D zdot = -bw_gamma * abs_rel * s[0] * zn1 - bw_beta * rel * zn1 * az + bw_a * rel;
        d[6] = Select(drives, zdot, D{});
        d[7] = Select(drives, ydot, D{});
        d[8] = Select(drives, -bw_eta * (u - bw_phi), D{});
      } else {
        damper = ((offset + k_d * x) + c_po * xd) + f_y * Tanh((xd + lambda1_sign) * lambda2);
      }
      const D command = Select(clip & (force * xd < 0.0), D{}, force);
      D seat_link = (c_s * xd + k_s * x) + Select(drives, damper, command);
      if (p.end_stops) seat_link = seat_link + EndStopForce(x, xd);
      const D rs = -seat_link + 0.0;
      if (p.platform) {
        d[0] = z[1];
        d[1] = ss * rs + sv * input;
        d[2] = z[3];
        d[3] = input;
        d[4] = D{};
        d[5] = D{};
        return;
      }
      const D susp = c_v * (z[3] - z[5]) + k_v * (z[2] - z[4]);
      const D rv = seat_link - susp;
      const D rt = susp - k_t * (z[4] - input);
      d[0] = z[1];
      d[1] = ss * rs + sv * rv;
      d[2] = z[3];
      d[3] = sv * rs + vv * rv;
      d[4] = z[5];
      d[5] = rt * inv_m_t;
    }

    D c_s, k_s, c_v, k_v, k_t, inv_m_t;
    D stop_free, stop_k, stop_k3, stop_c, stop_ramp;
    D ss, sv, vv;
    D offset, k_d, c_po, f_y, lambda1_sign, lambda2, force;
    D bw_c0a, bw_c0b, bw_k0, bw_c1a, bw_c1b, bw_k1, bw_x0, bw_alpha_a, bw_alpha_b, bw_gamma, bw_beta, bw_a,
        bw_n, bw_eta, bw_z_sat, bw_phi;
    M drives, clip;
  };

  // one period of every lane, as RunLoop::Integrate does: plant::Rk4Step over each plant step
  // with the base input interpolated linearly (a Bouc–Wen step in its lane's equal parts,
  // lanes that need fewer parts holding), the reference's exact step and e1 by the trapezoidal
  // rule
  static void Integrate(Lanes& lanes, const Period& p) {
    const int n = p.bouc_wen ? 9 : 6;
    const double dt = p.dt_s;
    const Group g(lanes);
    D phi[36], gamma0[6], gamma1[6];
    for (int i = 0; i < 36; ++i) phi[i] = Load(lanes.ref_phi[i]);
    for (int i = 0; i < 6; ++i) {
      gamma0[i] = Load(lanes.ref_gamma0[i]);
      gamma1[i] = Load(lanes.ref_gamma1[i]);
    }
    D x[9], zr[6];
    for (int i = 0; i < n; ++i) x[i] = Load(lanes.x[i]);
    for (int i = 0; i < 6; ++i) zr[i] = Load(lanes.zr[i]);
    D e1 = Load(lanes.e1);
    D steps{};
    for (int j = 0; j < p.sub; ++j) {
      double a[W], b[W];
      for (int l = 0; l < W; ++l) {
        a[l] = p.road[l][j];
        b[l] = p.road[l][j + 1];
      }
      const D za = Load(a);
      const D rise = Load(b) - za;
      D x_next[9];
      for (int i = 0; i < n; ++i) x_next[i] = x[i];
      const D parts = p.bouc_wen ? g.BwParts(x, dt) : Splat(1.0);
      steps = steps + parts;
      double each[W];
      Store(each, parts);
      double most = 1.0;
      for (const double v : each) most = v > most ? v : most;
      const D h = dt / parts;
      const D half = 0.5 * h;
      const D sixth = h / 6.0;
      for (int r = 0; r < static_cast<int>(most); ++r) {
        const D t_part = static_cast<double>(r) * h;
        const D in_start = za + rise * ((t_part + 0.0) / dt);
        const D in_mid = za + rise * ((t_part + half) / dt);
        const D in_end = za + rise * ((t_part + h) / dt);
        D k1[9], k2[9], k3[9], k4[9], s[9];
        g.Derivative(x_next, in_start, p, k1);
        for (int i = 0; i < n; ++i) s[i] = x_next[i] + half * k1[i];
        g.Derivative(s, in_mid, p, k2);
        for (int i = 0; i < n; ++i) s[i] = x_next[i] + half * k2[i];
        g.Derivative(s, in_mid, p, k3);
        for (int i = 0; i < n; ++i) s[i] = x_next[i] + h * k3[i];
        g.Derivative(s, in_end, p, k4);
        // a lane whose step has fewer parts than r holds its state
        const M active = static_cast<double>(r) < parts;
        for (int i = 0; i < n; ++i) {
          x_next[i] = Select(active, x_next[i] + sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]), x_next[i]);
        }
      }
      D zr_next[6];
      for (int i = 0; i < 6; ++i) {
        D sum = phi[6 * i] * zr[0];
        for (int c = 1; c < 6; ++c) sum = sum + phi[6 * i + c] * zr[c];
        zr_next[i] = (sum + gamma0[i] * za) + gamma1[i] * rise;
      }
      e1 = e1 + 0.5 * dt * ((x[0] - zr[0]) + (x_next[0] - zr_next[0]));
      for (int i = 0; i < n; ++i) x[i] = x_next[i];
      for (int i = 0; i < 6; ++i) zr[i] = zr_next[i];
    }
    for (int i = 0; i < n; ++i) Store(lanes.x[i], x[i]);
    for (int i = 0; i < 6; ++i) Store(lanes.zr[i], zr[i]);
    Store(lanes.e1, e1);
    Store(lanes.rk4_steps, steps);
  }

  static void TanhOf(const double* y, double* out, int n) {
    for (int i = 0; i < n; i += W) {
      double in[W] = {}, res[W];
      for (int l = 0; l < W && i + l < n; ++l) in[l] = y[i + l];
      Store(res, Tanh(Load(in)));
      for (int l = 0; l < W && i + l < n; ++l) out[i + l] = res[l];
    }
  }
};

}  // namespace seatbench::bench::batch::detail
