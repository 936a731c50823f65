// Spherical-Earth geometry for the navaid models (TM X-3491, "External Navaids"):
// Earth radius Re = 6378.1631 km, latitude positive north, longitude positive east (negative west).
#pragma once
#include <Eigen/Dense>

namespace avfed::models::navaid {

inline constexpr double kEarthRadiusM = 6378163.1;  // TM X-3491 / the memo's Earth model

// A point over the sphere: height positive up above the sphere (an aircraft's height is -Z).
struct GeoPoint {
  double lat_rad = 0, lon_rad = 0, height_m = 0;
};

// Earth-centred Cartesian coordinates of a point, radius (Re + h).
Eigen::Vector3d ToCartesian(const GeoPoint& p, double re);
// The inverse on the sphere: latitude, longitude and height of a Cartesian point.
GeoPoint FromCartesian(const Eigen::Vector3d& r, double re);
// Central angle between two points, atan2(|u1 x u2|, u1 . u2) (accurate at every separation).
double CentralAngle(const GeoPoint& a, const GeoPoint& b);
// Straight-line (slant) range between two points over the sphere, m.
double SlantRange(const GeoPoint& a, const GeoPoint& b, double re);
// Line of sight over the sphere: the straight segment clears the surface iff the central angle
// does not exceed the sum of both geometric horizon angles acos(Re / (Re + h)) (h < 0 counts 0).
bool LineOfSight(const GeoPoint& a, const GeoPoint& b, double re);
// Great-circle distance on the sphere of radius re between the points' ground positions
// (TM X-3491 eq. (8) rho = Re acos(sin L1 sin L2 + cos L1 cos L2 cos(l2 - l1)), evaluated in the
// equivalent haversine form, which keeps full precision at short range).
double GreatCircleDistance(const GeoPoint& a, const GeoPoint& b, double re);

// Rotation from Earth-centred axes to the local (north, east, up) axes at `p`: rows n, e, u.
Eigen::Matrix3d LocalNorthEastUp(const GeoPoint& p);

}  // namespace avfed::models::navaid
