#include "avfed/avionics/register.hpp"

#include "avfed/avionics/loop.hpp"
#include "avfed/avionics/plant.hpp"
#include "avfed/avionics/printer.hpp"
#include "avfed/avionics/sensors.hpp"

namespace avfed::avionics {

void RegisterAll(fedkit::Registry& r) {
  r.SetProgram("avfed-avionics");
  r.Add<Helicopter>("helicopter");
  r.Add<Winds>("winds");
  r.Add<Imu>("imu");
  r.Add<AirData>("air_data");
  r.Add<Groundspeed>("groundspeed");
  r.Add<HeadingReference>("heading_reference");
  r.Add<AbsoluteAltitude>("absolute_altitude");
  r.Add<Dme>("dme");
  r.Add<Mls>("mls");
  r.Add<RangeDifference>("range_difference");
  r.Add<Navigator>("navigator");
  r.Add<Estimator>("estimator");
  r.Add<Guidance>("guidance");
  r.Add<Control>("control");
  r.Add<Pilot>("pilot");
  r.Add<Atc>("atc");
  r.Add<Cockpit>("cockpit");
  r.AddObserver<Printer>("printer");
}

}  // namespace avfed::avionics
