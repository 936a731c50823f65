#include "avfed/models/navaid_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace avfed::models::navaid {

Eigen::Vector3d ToCartesian(const GeoPoint& p, double re) {
  const double r = re + p.height_m;
  const double cl = std::cos(p.lat_rad);
  return {r * cl * std::cos(p.lon_rad), r * cl * std::sin(p.lon_rad), r * std::sin(p.lat_rad)};
}

GeoPoint FromCartesian(const Eigen::Vector3d& r, double re) {
  return {std::atan2(r.z(), std::hypot(r.x(), r.y())), std::atan2(r.y(), r.x()), r.norm() - re};
}

namespace {
Eigen::Vector3d Unit(const GeoPoint& p) { return ToCartesian({p.lat_rad, p.lon_rad, 0.0}, 1.0); }
double HorizonAngle(double h, double re) { return h > 0.0 ? std::acos(re / (re + h)) : 0.0; }
}  // namespace

double CentralAngle(const GeoPoint& a, const GeoPoint& b) {
  const Eigen::Vector3d ua = Unit(a), ub = Unit(b);
  return std::atan2(ua.cross(ub).norm(), ua.dot(ub));
}

double SlantRange(const GeoPoint& a, const GeoPoint& b, double re) {
  return (ToCartesian(a, re) - ToCartesian(b, re)).norm();
}

bool LineOfSight(const GeoPoint& a, const GeoPoint& b, double re) {
  return CentralAngle(a, b) <= HorizonAngle(a.height_m, re) + HorizonAngle(b.height_m, re);
}

double GreatCircleDistance(const GeoPoint& a, const GeoPoint& b, double re) {
  // acos(sin L1 sin L2 + cos L1 cos L2 cos dl) = 2 asin(sqrt(hav)), hav = sin^2(dL/2) + cos L1 cos L2 sin^2(dl/2).
  const double s1 = std::sin(0.5 * (b.lat_rad - a.lat_rad));
  const double s2 = std::sin(0.5 * (b.lon_rad - a.lon_rad));
  const double hav = s1 * s1 + std::cos(a.lat_rad) * std::cos(b.lat_rad) * s2 * s2;
  return re * 2.0 * std::asin(std::sqrt(std::clamp(hav, 0.0, 1.0)));
}

Eigen::Matrix3d LocalNorthEastUp(const GeoPoint& p) {
  const double sl = std::sin(p.lat_rad), cl = std::cos(p.lat_rad);
  const double so = std::sin(p.lon_rad), co = std::cos(p.lon_rad);
  Eigen::Matrix3d m;
  m << -sl * co, -sl * so, cl,  //
      -so, co, 0.0,             //
      cl * co, cl * so, sl;
  return m;
}

}  // namespace avfed::models::navaid
