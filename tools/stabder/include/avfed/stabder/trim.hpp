// Trim and quasi-static linearization of the tandem model (docs/ch47b-data.md sections 6.2, 6.3) and the
// 11 x 9 STABDER table with its cubic-in-airspeed fits (section 6.5).
#pragma once
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "avfed/stabder/tandem.hpp"

namespace avfed::stabder {

// Grid point: horizontal airspeed (signed, negative = rearward; the memo's eq. 26 airspeed is the
// horizontal sum of groundspeed and wind) and rate of descent (positive down), still air.
struct FlightCondition {
  double airspeed_mps = 0;
  double descent_rate_mps = 0;
};

struct TrimResult {
  bool converged = false;
  int iterations = 0;
  double pitch = 0, roll = 0, heading = 0;  // rad; heading chosen so that sideslip is zero
  Sticks sticks;
  Eigen::Vector3d air_velocity_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d residual_force_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d residual_moment_nm = Eigen::Vector3d::Zero();
  RotorStates rotor;
  Loads loads;
};

// Body-axis gravity for pitch and roll (yaw-pitch-roll Euler angles).
Eigen::Vector3d GravityBody(double g, double pitch, double roll);
// Air-relative body velocity for the condition at this attitude (zero sideslip where defined).
Eigen::Vector3d TrimAirVelocity(const FlightCondition& fc, double pitch, double roll, double* heading = nullptr);

// Newton trim of (pitch, roll, 4 sticks) on the six force and moment balances, p = q = r = 0.
TrimResult Trim(const TandemModel& m, const FlightCondition& fc, const TrimResult* start = nullptr);

// Columns of the derivative matrices: body air velocity u v w, rates p q r, sticks B C S R.
constexpr int kDerivativeColumns = 10;
// Rows: X/m, Y/m, Z/m (m/s^2 per unit), L/Ixx, M/Iyy, N/Izz (rad/s^2 per unit) - the memo's eq. 14 form.
using DerivativeMatrix = Eigen::Matrix<double, 6, kDerivativeColumns>;

// Five-point central differences (Cao et al. 2009) with steps 1 ft/s, 0.01 rad/s and 0.1 in,
// times step_scale; the rotor is re-solved to equilibrium at every evaluation (quasi-static).
DerivativeMatrix Linearize(const TandemModel& m, const TrimResult& trim, double step_scale = 1.0);

// Per-axis normalized aerodynamic acceleration (forces / m, moments / own inertia), no gravity.
Eigen::Matrix<double, 6, 1> NormalizedLoads(const TandemModel& m, const Loads& l);

// The whole table.
struct TablePoint {
  FlightCondition condition;
  TrimResult trim;
  DerivativeMatrix derivatives;
  double step_halving_change = 0;  // A2: max relative change of any derivative, h -> h/2
  bool vortex_ring = false;
};

struct Table {
  std::vector<double> airspeeds_kt, descent_rates_mps;
  std::vector<TablePoint> points;  // index = descent_index * airspeeds + airspeed_index
  std::string parameter_file;
  std::uint64_t parameter_hash = 0;
  double generation_seconds = 0;
  const TablePoint& At(std::size_t descent_index, std::size_t airspeed_index) const {
    return points[descent_index * airspeeds_kt.size() + airspeed_index];
  }
};

Table BuildTable(const TandemModel& m, const std::vector<double>& airspeeds_kt,
                 const std::vector<double>& descent_rates_mps, bool step_check = true);

// Serialized table text (TOML): header with units, conventions and parameter hash, raw values,
// cubic fit coefficients, diagnostics.
std::string WriteTable(const Table& t);
// Value of table item `item` (models/helicopter/stabder_table.hpp order) at a point.
double ItemValue(const TablePoint& p, int item);

constexpr double kKnot = 1852.0 / 3600.0;  // m/s per knot (exact)

}  // namespace avfed::stabder
