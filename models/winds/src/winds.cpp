#include "avfed/models/winds/winds.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "avfed/base/random.hpp"

namespace avfed::models::winds {

void WindConfig::Validate() const {
  if (model < 1 || model > 3) throw std::invalid_argument("model must be 1, 2 or 3");
  if (shear.size() > 4) throw std::invalid_argument("at most 4 shear points (memo)");
  for (std::size_t i = 1; i < shear.size(); ++i)
    if (!(shear[i].height_m > shear[i - 1].height_m)) throw std::invalid_argument("shear heights must increase");
  for (const auto* ch : {&horizontal_speed, &horizontal_direction, &vertical_speed})
    if (ch->sigma < 0 || !(ch->correlation_distance_m > 0))
      throw std::invalid_argument("sigma >= 0 and correlation distance > 0 required");
  if (gust_sigma_horizontal < 0 || gust_sigma_vertical < 0) throw std::invalid_argument("gust sigma must be >= 0");
}

WindModel::WindModel(WindConfig c) : c_(std::move(c)) { c_.Validate(); }

void WindModel::Shear(double h, double& speed, double& dir) const {
  const auto& p = c_.shear;
  if (p.empty()) {
    speed = 0;
    dir = 0;
    return;
  }
  if (h <= p.front().height_m) {
    speed = p.front().speed_mps;
    dir = p.front().direction_from_north_rad;
    return;
  }
  if (h >= p.back().height_m) {  // hold the top point above it
    speed = p.back().speed_mps;
    dir = p.back().direction_from_north_rad;
    return;
  }
  std::size_t i = 0;
  while (h > p[i + 1].height_m) ++i;
  const double f = (h - p[i].height_m) / (p[i + 1].height_m - p[i].height_m);
  speed = p[i].speed_mps + f * (p[i + 1].speed_mps - p[i].speed_mps);
  dir = p[i].direction_from_north_rad + f * (p[i + 1].direction_from_north_rad - p[i].direction_from_north_rad);
}

namespace {
// Exact discretization of x' = -x / tau + w, E[w w] = Q = 2 sigma^2 / tau (memo eq. 9):
// x_k+1 = a x_k + sigma sqrt(1 - a^2) N, a = exp(-dt / tau), tau = dW / groundspeed (memo eq. 12).
void Correlated(double& x, const CorrelatedChannel& ch, double groundspeed, double dt, double n) {
  if (ch.sigma == 0) return;       // exactly model 2
  if (!(groundspeed > 0)) return;  // tau infinite: the correlated wind is frozen
  const double a = std::exp(-dt * groundspeed / ch.correlation_distance_m);
  x = a * x + ch.sigma * std::sqrt(1 - a * a) * n;
}
}  // namespace

WindSample WindModel::Step(const WindInputs& in, std::int64_t k, double dt, WindState& s) const {
  WindSample o;
  if (c_.model == 1) return o;
  double speed, dir;
  Shear(-in.altitude_down_m, speed, dir);
  double vertical = 0;
  if (c_.model == 3) {
    const auto idx = static_cast<std::uint64_t>(k);
    const std::string& fed = c_.federate_name;
    using avfed::base::RandomStream;
    if (c_.horizontal_speed.sigma > 0)
      Correlated(s.speed_correlated, c_.horizontal_speed, in.groundspeed_mps, dt,
                 RandomStream(c_.seed, fed, "speed").Gaussian(idx));
    if (c_.horizontal_direction.sigma > 0)
      Correlated(s.direction_correlated, c_.horizontal_direction, in.groundspeed_mps, dt,
                 RandomStream(c_.seed, fed, "direction").Gaussian(idx));
    if (c_.vertical_speed.sigma > 0)
      Correlated(s.vertical_correlated, c_.vertical_speed, in.groundspeed_mps, dt,
                 RandomStream(c_.seed, fed, "vertical").Gaussian(idx));
    if (c_.horizontal_speed.sigma > 0) speed += s.speed_correlated;
    if (c_.horizontal_direction.sigma > 0) dir += s.direction_correlated;
    if (c_.vertical_speed.sigma > 0) vertical += s.vertical_correlated;
    if (c_.gust_sigma_horizontal > 0)
      speed += c_.gust_sigma_horizontal * RandomStream(c_.seed, fed, "gust_horizontal").Gaussian(idx);
    if (c_.gust_sigma_vertical > 0)
      vertical += c_.gust_sigma_vertical * RandomStream(c_.seed, fed, "gust_vertical").Gaussian(idx);
  }
  o.horizontal_speed_mps = speed;
  o.direction_from_north_rad = dir;
  o.vertical_speed_mps = vertical;
  // The direction names the tail of the vector (where the wind comes from): the air moves the other way.
  // 0 - x (not -x): no wind gives +0.0, bit-identical to model 1.
  o.wind_ned = {0.0 - speed * std::cos(dir), 0.0 - speed * std::sin(dir), vertical};
  return o;
}

}  // namespace avfed::models::winds
