#include "guidance/sac.h"

#include <algorithm>
#include <cmath>

namespace interceptor {

void SacChannel::Reset(double v0) {
  v_r_ = v0;
  k_e_ = p_.k_e0;
  k_x_ = 0;
  k_u_ = 1;
}

double SacChannel::Update(double desired, double measured, double dt) {
  // Reference model (exact discretisation of the first-order lag).
  const double a = std::exp(-dt / p_.tau);
  v_r_ = a * v_r_ + (1 - a) * desired;
  const double e = v_r_ - measured;
  // Adaptation with leakage toward the nominal gains (0, 0, 1).
  k_e_ += (p_.gamma_e * e * e - p_.sigma * (k_e_ - p_.k_e0)) * dt;
  k_x_ += (p_.gamma_x * e * v_r_ - p_.sigma * k_x_) * dt;
  k_u_ += (p_.gamma_u * e * desired - p_.sigma * (k_u_ - 1)) * dt;
  k_e_ = std::clamp(k_e_, 0.0, p_.k_e_max);
  k_x_ = std::clamp(k_x_, -p_.k_x_max, p_.k_x_max);
  k_u_ = std::clamp(k_u_, 0.0, p_.k_u_max);
  // Algorithm 4, step 4.
  return k_e_ * e + k_x_ * v_r_ + k_u_ * desired;
}

void AdaptiveVelocityController::Reset(const Vec3& v) {
  for (int i = 0; i < 3; ++i) ch_[static_cast<size_t>(i)].Reset(v[i]);
  yaw_.Reset();
}

AdaptiveVelocityController::Output AdaptiveVelocityController::Update(const Vec3& v_des, double r_des, const Vec3& v,
                                                                      double r, double dt) {
  Output out{v_des, r_des};
  if (!v_des.allFinite() || !v.allFinite() || !std::isfinite(r_des) || !std::isfinite(r) || !(dt > 0)) {
    Reset(v.allFinite() ? v : Vec3::Zero());
    return out;
  }
  for (int i = 0; i < 3; ++i) out.v_W[i] = ch_[static_cast<size_t>(i)].Update(v_des[i], v[i], dt);
  out.yaw_rate = yaw_.Update(r_des, r, dt);
  return out;
}

}  // namespace interceptor
