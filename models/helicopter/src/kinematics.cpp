#include "avfed/models/helicopter/kinematics.hpp"

#include <cmath>

namespace avfed::models::helicopter {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Matrix3d BodyToNed(double ph, double th, double ps) {
  const double cf = std::cos(ph), sf = std::sin(ph), ct = std::cos(th), st = std::sin(th), cp = std::cos(ps),
               sp = std::sin(ps);
  Matrix3d C;
  C << ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp, ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,
      -st, sf * ct, cf * ct;
  return C;
}

Vector3d TransportRate(const KinematicState& s, const EarthModel& e) {
  const double RH = e.radius_m - s.altitude_down;  // memo eq. 25
  const Vector3d& V = s.velocity_ned;
  return {V.y() / RH, -V.x() / RH, -V.y() * std::tan(s.latitude) / RH};
}

KinematicState KinematicRates(const KinematicState& s, const Vector3d& f_b, const Vector3d& wdot, const EarthModel& e) {
  KinematicState d;
  const Matrix3d C = BodyToNed(s.roll, s.pitch, s.yaw);
  const Vector3d w_en = TransportRate(s, e);
  d.velocity_ned = C * f_b + Vector3d(0, 0, e.gravity_mps2) - w_en.cross(s.velocity_ned);  // eq. 18
  d.rates_body = wdot;                                                                     // eq. 20
  const Vector3d w_nb = s.rates_body - C.transpose() * w_en;                               // eq. 23
  const double p = w_nb.x(), q = w_nb.y(), r = w_nb.z();
  const double sf = std::sin(s.roll), cf = std::cos(s.roll), tt = std::tan(s.pitch), ct = std::cos(s.pitch);
  d.roll = p + (q * sf + r * cf) * tt;  // eq. 22
  d.pitch = q * cf - r * sf;
  d.yaw = (q * sf + r * cf) / ct;
  const double RH = e.radius_m - s.altitude_down;
  d.latitude = s.velocity_ned.x() / RH;  // eq. 24
  d.longitude = s.velocity_ned.y() / (RH * std::cos(s.latitude));
  d.altitude_down = s.velocity_ned.z();
  return d;
}

namespace {
KinematicState Add(const KinematicState& s, const KinematicState& d, double h) {
  KinematicState o;
  o.velocity_ned = s.velocity_ned + h * d.velocity_ned;
  o.rates_body = s.rates_body + h * d.rates_body;
  o.roll = s.roll + h * d.roll;
  o.pitch = s.pitch + h * d.pitch;
  o.yaw = s.yaw + h * d.yaw;
  o.latitude = s.latitude + h * d.latitude;
  o.longitude = s.longitude + h * d.longitude;
  o.altitude_down = s.altitude_down + h * d.altitude_down;
  return o;
}
}  // namespace

KinematicState IntegrateRk4(const KinematicState& s, double dt, const ForceFunction& forces, const EarthModel& e) {
  auto rate = [&](const KinematicState& x) {
    Vector3d f, w;
    forces(x, f, w);
    return KinematicRates(x, f, w, e);
  };
  const KinematicState k1 = rate(s);
  const KinematicState k2 = rate(Add(s, k1, dt / 2));
  const KinematicState k3 = rate(Add(s, k2, dt / 2));
  const KinematicState k4 = rate(Add(s, k3, dt));
  KinematicState o = Add(s, k1, dt / 6);
  o = Add(o, k2, dt / 3);
  o = Add(o, k3, dt / 3);
  o = Add(o, k4, dt / 6);
  o.yaw = std::remainder(o.yaw, 2 * M_PI);
  return o;
}

}  // namespace avfed::models::helicopter
