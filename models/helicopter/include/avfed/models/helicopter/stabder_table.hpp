// STABDER run-time table (NASA TM X-3491, "Stability derivatives (STABDER)"): trims and
// stability/control derivatives on 11 airspeeds x 9 descent rates, a third-order fit in airspeed
// per descent-rate column and linear interpolation in descent rate. The table file is written by
// tools/stabder (avfed-stabder) from the nonlinear tandem model; it is never typed in.
#pragma once
#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

namespace avfed::models::helicopter {

// Items of the table, in file order: 9 trims then the 6 x 10 coupled derivatives (row-major).
constexpr int kTrimItemCount = 9;
constexpr int kDerivativeRows = 6, kDerivativeCols = 10;
constexpr int kItemCount = kTrimItemCount + kDerivativeRows * kDerivativeCols;
inline constexpr std::array<const char*, kTrimItemCount> kTrimItemNames = {
    "pitch", "roll", "stick_longitudinal", "stick_collective", "stick_lateral", "stick_directional", "u_air",
    "v_air", "w_air"};
inline constexpr std::array<const char*, kDerivativeRows> kForceNames = {"X", "Y", "Z", "L", "M", "N"};
inline constexpr std::array<const char*, kDerivativeCols> kVariableNames = {"u", "v",  "w",  "p",  "q",
                                                                            "r", "dB", "dC", "dS", "dR"};
std::string ItemName(int item);
std::string ItemUnit(int item);

// Least-squares cubic y ~ c0 + c1 x + c2 x^2 + c3 x^3 (x = airspeed_kt / 100).
std::array<double, 4> FitCubic(const std::vector<double>& x, const std::vector<double>& y);
inline double EvalCubic(const std::array<double, 4>& c, double x) { return c[0] + x * (c[1] + x * (c[2] + x * c[3])); }

// Body air velocity for horizontal airspeed V (signed), descent rate (down) and attitude, with the
// heading crabbed so that sideslip is zero (the table's trim convention); crab = that heading
// relative to the air track. Shared by the tool and the run-time model.
Eigen::Vector3d ZeroSideslipAirVelocity(double airspeed, double descent_rate, double pitch, double roll,
                                        double* crab = nullptr);

using DerivativeMatrix = Eigen::Matrix<double, kDerivativeRows, kDerivativeCols>;

// Trims and derivatives at one operating point.
struct StabderPoint {
  double airspeed_mps = 0, descent_rate_mps = 0;                // the operating point actually evaluated (clamped)
  double pitch = 0, roll = 0;                                   // trim attitude, rad
  std::array<double, 4> sticks{};                               // trim sticks dB dC dS dR, m
  Eigen::Vector3d air_velocity_body = Eigen::Vector3d::Zero();  // trim u_aN v_aN w_aN, m/s
  // Rows X/m Y/m Z/m L/Ixx M/Iyy N/Izz; columns u v w p q r dB dC dS dR (SI).
  DerivativeMatrix derivatives = DerivativeMatrix::Zero();
  bool clamped = false;
};

// How the table is evaluated between grid airspeeds: the memo's cubic fit (default), or
// straight-line interpolation of the raw grid values (exact at the grid points; useful near hover,
// where one cubic over -40..160 kt smears the transition region).
enum class TableMethod { kCubicFit, kRawLinear };

class StabderTable {
 public:
  // raw[(item * descent_rates.size() + d) * airspeeds_kt.size() + v] and
  // fit[(item * descent_rates.size() + d) * 4 + k] (the file's order). Throws std::invalid_argument
  // for a grid smaller than 4 airspeeds x 2 descent rates or arrays of the wrong size.
  StabderTable(std::vector<double> airspeeds_kt, std::vector<double> descent_rates, std::vector<double> raw,
               std::vector<double> fit, std::string parameter_hash);

  // Cubic in airspeed for the two bracketing descent-rate columns, linear in descent rate;
  // operating points outside the grid are clamped to it (flagged).
  StabderPoint Evaluate(double airspeed_mps, double descent_rate_mps,
                        TableMethod method = TableMethod::kCubicFit) const;
  // The raw grid value (no fit), for validation.
  double Raw(int item, std::size_t descent_index, std::size_t airspeed_index) const;
  double Fit(int item, std::size_t descent_index, int power) const;

  const std::vector<double>& AirspeedsKt() const { return airspeeds_kt_; }
  const std::vector<double>& DescentRates() const { return descent_rates_; }
  const std::string& ParameterHash() const { return parameter_hash_; }

 private:
  std::vector<double> airspeeds_kt_, descent_rates_;
  std::vector<double> raw_;  // [item][descent][airspeed]
  std::vector<double> fit_;  // [item][descent][4]
  std::string parameter_hash_;
};

}  // namespace avfed::models::helicopter
