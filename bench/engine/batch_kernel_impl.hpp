#pragma once
// The batch kernel for W lanes (batch_kernel.hpp) in GCC/Clang vector extensions, as one class
// template: batch_kernel_{sse2,avx2,avx512}.cpp each instantiate it with W = kLanes and a Tag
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
  static D Tanh(D y) {
    constexpr unsigned long long kSignBit = 0x8000000000000000ULL;
    const U sign = (U)y & kSignBit;
    const D a = (D)((U)y & ~kSignBit);
    // beyond 19 the result is ±1 whatever exp gives: clamped into ExpNegative's domain
    // (a NaN stays NaN: the comparison is false)
    const D e = damper::ExpNegative<D, U, Tag>(-2.0 * Select(a > 19.5, Splat(19.5), a));
    const D t = Select(a > 19.0, Splat(1.0), (1.0 - e) / (1.0 + e));
    return (D)((U)t | sign);
  }

  struct Group {
    // the parameters of W lanes from lane `first`
    explicit Group(const Lanes& l, int first)
        : c_s(Load(l.c_s + first)),
          k_s(Load(l.k_s + first)),
          c_v(Load(l.c_v + first)),
          k_v(Load(l.k_v + first)),
          k_t(Load(l.k_t + first)),
          inv_m_t(Load(l.inv_m_t + first)),
          stop_free(Load(l.stop_free + first)),
          stop_k(Load(l.stop_k + first)),
          stop_k3(Load(l.stop_k3 + first)),
          stop_c(Load(l.stop_c + first)),
          stop_ramp(Load(l.stop_ramp + first)),
          ss(Load(l.ss + first)),
          sv(Load(l.sv + first)),
          vv(Load(l.vv + first)),
          offset(Load(l.offset + first)),
          k_d(Load(l.k_d + first)),
          c_po(Load(l.c_po + first)),
          f_y(Load(l.f_y + first)),
          lambda1_sign(Load(l.lambda1_sign + first)),
          lambda2(Load(l.lambda2 + first)),
          force(Load(l.force + first)),
          drives(Load(l.drives + first) > 0.5),
          clip(Load(l.clip + first) > 0.5) {}

    // plant/end_stop.hpp EndStopForce
    D EndStopForce(D x, D xd) const {
      const M negative = x < 0.0;
      const D delta = Select(negative, -x, x) - stop_free;
      const D sign = Select(negative, Splat(-1.0), Splat(1.0));
      const D ramp = Select(delta < stop_ramp, delta / stop_ramp, Splat(1.0));
      const D push = (stop_k * delta + stop_k3 * delta * delta * delta) + stop_c * ramp * sign * xd;
      return Select(delta <= 0.0, D{}, Select(push > 0.0, sign * push, D{}));
    }

    // QuarterSeatModel::Derivative with DirectPath's forces (the damper at the held voltage,
    // or the force command) and the held mass inverse
    void Derivative(const D* z, D input, bool end_stops, bool platform, D* d) const {
      const D x = z[0] - z[2];
      const D xd = z[1] - z[3];
      const D damper = ((offset + k_d * x) + c_po * xd) + f_y * Tanh((xd + lambda1_sign) * lambda2);
      const D command = Select(clip & (force * xd < 0.0), D{}, force);
      D seat_link = (c_s * xd + k_s * x) + Select(drives, damper, command);
      if (end_stops) seat_link = seat_link + EndStopForce(x, xd);
      const D rs = -seat_link + 0.0;
      if (platform) {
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
    M drives, clip;
  };

  // one period of every lane in use, as RunLoop::Integrate does: plant::Rk4Step with the base
  // input interpolated linearly over each plant step (one part per step: the stateless damper),
  // the reference's exact step and e1 by the trapezoidal rule
  static void Integrate(Lanes& lanes, const Period& p) {
    const double h = p.dt_s;
    for (int first = 0; first < p.runs; first += W) {
      const Group g(lanes, first);
      D phi[36], gamma0[6], gamma1[6];
      for (int i = 0; i < 36; ++i) phi[i] = Load(lanes.ref_phi[i] + first);
      for (int i = 0; i < 6; ++i) {
        gamma0[i] = Load(lanes.ref_gamma0[i] + first);
        gamma1[i] = Load(lanes.ref_gamma1[i] + first);
      }
      D x[6], zr[6];
      for (int i = 0; i < 6; ++i) {
        x[i] = Load(lanes.x[i] + first);
        zr[i] = Load(lanes.zr[i] + first);
      }
      D e1 = Load(lanes.e1 + first);
      for (int j = 0; j < p.sub; ++j) {
        double a[W], b[W];
        for (int l = 0; l < W; ++l) {
          a[l] = p.road[first + l][j];
          b[l] = p.road[first + l][j + 1];
        }
        const D za = Load(a);
        const D rise = Load(b) - za;
        const D in_start = za + rise * 0.0;
        const D in_mid = za + rise * 0.5;
        const D in_end = za + rise * 1.0;
        D k1[6], k2[6], k3[6], k4[6], s[6];
        g.Derivative(x, in_start, p.end_stops, p.platform, k1);
        for (int i = 0; i < 6; ++i) s[i] = x[i] + 0.5 * h * k1[i];
        g.Derivative(s, in_mid, p.end_stops, p.platform, k2);
        for (int i = 0; i < 6; ++i) s[i] = x[i] + 0.5 * h * k2[i];
        g.Derivative(s, in_mid, p.end_stops, p.platform, k3);
        for (int i = 0; i < 6; ++i) s[i] = x[i] + h * k3[i];
        g.Derivative(s, in_end, p.end_stops, p.platform, k4);
        D x_next[6], zr_next[6];
        for (int i = 0; i < 6; ++i) x_next[i] = x[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        for (int i = 0; i < 6; ++i) {
          D sum = phi[6 * i] * zr[0];
          for (int c = 1; c < 6; ++c) sum = sum + phi[6 * i + c] * zr[c];
          zr_next[i] = (sum + gamma0[i] * za) + gamma1[i] * rise;
        }
        e1 = e1 + 0.5 * h * ((x[0] - zr[0]) + (x_next[0] - zr_next[0]));
        for (int i = 0; i < 6; ++i) {
          x[i] = x_next[i];
          zr[i] = zr_next[i];
        }
      }
      for (int i = 0; i < 6; ++i) {
        Store(lanes.x[i] + first, x[i]);
        Store(lanes.zr[i] + first, zr[i]);
      }
      Store(lanes.e1 + first, e1);
    }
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
