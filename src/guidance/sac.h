// The simple adaptive control add-on of the paper's Algorithm 4, between the mission's desired
// velocity and the autopilot, one channel per axis (v_x, v_y, v_z in W) and one for the yaw rate.
//
// Per channel: a first-order reference model V_r' = (V_des - V_r) / tau gives the desired
// response; e = V_r - V; the command to the autopilot is
//   V_d = k_e e + k_x V_r + k_u V_des
// with gains adapted by the SAC laws (Kaufman, Barkana, Sobel): k_e' = g_e e^2,
// k_x' = g_x e V_r, k_u' = g_u e V_des, each with a sigma leakage toward its nominal value so
// that the gains stay bounded. The nominal gains (k_e0, 0, 1) pass V_des through plus a
// proportional correction of the reference-model error.
//
//   inputs  desired velocity and yaw rate, measured velocity and yaw rate, dt (20-100 Hz)
//   outputs commanded velocity and yaw rate
#pragma once

#include <array>

#include "core/frames.h"

namespace interceptor {

struct SacChannelParams {
  double tau = 0.1;      // [s] reference-model time constant
  double gamma_e = 0.8;  // adaptation rates
  double gamma_x = 0.3;
  double gamma_u = 0.3;
  double sigma = 0.05;    // [1/s] leakage toward the nominal gains
  double k_e0 = 6.0;      // nominal error gain (tuned in the simulator: mass +20 % and a gust)
  double k_e_max = 10.0;  // gain bounds
  double k_x_max = 1.0;
  double k_u_max = 2.0;
};

class SacChannel {
 public:
  explicit SacChannel(const SacChannelParams& p = {}) : p_(p) { Reset(); }
  double Update(double desired, double measured, double dt);
  double reference() const { return v_r_; }
  double k_e() const { return k_e_; }
  double k_x() const { return k_x_; }
  double k_u() const { return k_u_; }
  void Reset(double v0 = 0);

 private:
  SacChannelParams p_;
  double v_r_ = 0;
  double k_e_ = 1, k_x_ = 0, k_u_ = 1;
};

class AdaptiveVelocityController {
 public:
  explicit AdaptiveVelocityController(const SacChannelParams& xy = {}, const SacChannelParams& z = {},
                                      const SacChannelParams& yaw = {})
      : ch_{SacChannel(xy), SacChannel(xy), SacChannel(z)}, yaw_(yaw) {}
  struct Output {
    Vec3 v_W = Vec3::Zero();
    double yaw_rate = 0;
  };
  // Non-finite inputs reset the channels and return the desired values unchanged.
  Output Update(const Vec3& v_des_W, double yaw_rate_des, const Vec3& v_W, double yaw_rate, double dt);
  void Reset(const Vec3& v_W = Vec3::Zero());
  const SacChannel& channel(int i) const { return ch_[static_cast<size_t>(i)]; }

 private:
  std::array<SacChannel, 3> ch_;
  SacChannel yaw_;
};

}  // namespace interceptor
