// International Standard Atmosphere (ICAO 1964 / ISO 2533): the standard-atmosphere functions of
// R-64 eqs. 81-83 (the report's Report 62 tabulates the 1940s standard, which agrees in the
// troposphere to the accuracy needed here).
#include <algorithm>
#include <cmath>

#include "avfed/models/fixedwing/airplane.hpp"

namespace avfed::models::fixedwing {

Atmosphere StandardAtmosphere(double h) {
  constexpr double T0 = 288.15, p0 = 101325, lapse = 0.0065, R = 287.05287, g0 = 9.80665, gamma = 1.4;
  constexpr double h_tropopause = 11000;
  Atmosphere a;
  const double hc = std::clamp(h, -1000.0, 20000.0);
  if (hc <= h_tropopause) {
    a.temperature = T0 - lapse * hc;
    a.pressure = p0 * std::pow(a.temperature / T0, g0 / (lapse * R));
  } else {
    const double T11 = T0 - lapse * h_tropopause;
    const double p11 = p0 * std::pow(T11 / T0, g0 / (lapse * R));
    a.temperature = T11;
    a.pressure = p11 * std::exp(-g0 * (hc - h_tropopause) / (R * T11));
  }
  a.density = a.pressure / (R * a.temperature);
  a.speed_of_sound = std::sqrt(gamma * R * a.temperature);
  return a;
}

}  // namespace avfed::models::fixedwing
