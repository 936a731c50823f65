// The avionics federates of the TM X-3491 loop (thin wrappers around the pure models).
#pragma once
#include "avfed/fedkit/core.hpp"

namespace avfed::avionics {

// Every avionics kind: helicopter, winds, imu, air_data, groundspeed, heading_reference,
// absolute_altitude, navaid, navigator (and, as they land, the loop federates).
void RegisterAll(fedkit::Registry& registry);

}  // namespace avfed::avionics
