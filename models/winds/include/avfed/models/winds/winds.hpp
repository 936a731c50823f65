// Winds module of NASA TM X-3491 ("Winds"), run at the helicopter's rate.
//   Model 1: zero wind (default).
//   Model 2: constant wind or shear, up to 4 points (height, speed, direction), straight-line
//            interpolation in height, the end points held outside; no vertical wind.
//   Model 3: model 2 plus exponentially correlated winds in horizontal speed, horizontal direction
//            and vertical speed (each sigma and correlation distance dW; tau = dW / groundspeed,
//            white-noise strength Q = 2 sigma^2 / tau, memo eqs. 9 and 12), plus random gusts
//            E = sigma N (memo eq. 1). Draws come from counter-based streams indexed by the step.
// Model 3 with every sigma zero equals model 2 bit for bit; model 2 with no points equals model 1.
#pragma once
#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

namespace avfed::models::winds {

struct ShearPoint {
  double height_m = 0;  // height above the surface (= -Z), m
  double speed_mps = 0;
  double direction_from_north_rad = 0;  // to the tail of the vector: the direction the wind comes from
};

struct CorrelatedChannel {
  double sigma = 0;                   // m/s, or rad for the direction channel
  double correlation_distance_m = 0;  // dW
};

struct WindConfig {
  int model = 1;
  std::vector<ShearPoint> shear;  // at most 4
  // Correlation distances: defaults are Dryden scale lengths (MIL-F-8785C, low altitude, R/E).
  CorrelatedChannel horizontal_speed{0, 533.4}, horizontal_direction{0, 533.4}, vertical_speed{0, 152.4};
  double gust_sigma_horizontal = 0, gust_sigma_vertical = 0;  // m/s
  std::uint64_t seed = 0;
  std::string federate_name = "winds";  // random-stream key

  // Throws std::invalid_argument for a model outside 1..3, more than 4 or unordered shear points,
  // negative sigmas or non-positive correlation distances.
  void Validate() const;
};

struct WindState {
  double speed_correlated = 0, direction_correlated = 0, vertical_correlated = 0;
};

struct WindInputs {
  double altitude_down_m = 0;  // helicopter Z (positive down)
  double groundspeed_mps = 0;  // sets tau = dW / groundspeed
};

struct WindSample {
  Eigen::Vector3d wind_ned = Eigen::Vector3d::Zero();                                     // velocity of the air mass
  double horizontal_speed_mps = 0, direction_from_north_rad = 0, vertical_speed_mps = 0;  // vertical positive down
};

class WindModel {
 public:
  explicit WindModel(WindConfig c);
  // Shear (model 2) part only.
  void Shear(double height_m, double& speed, double& direction) const;
  // Wind for step `step_index` (the frame count, which indexes the random draws) of length dt;
  // advances the correlated states from the previous step.
  WindSample Step(const WindInputs& in, std::int64_t step_index, double dt, WindState& s) const;
  const WindConfig& Config() const { return c_; }

 private:
  WindConfig c_;
};

}  // namespace avfed::models::winds
