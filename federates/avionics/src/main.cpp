// bin/avfed-avionics: hosts every avionics federate kind (helicopter, winds, IMU modules, onboard
// sensors, navaids, navigator); the scenario's `kind` picks one per process.
#include "avfed/avionics/register.hpp"
#include "avfed/fedkit/runner.hpp"

int main(int argc, char** argv) {
  avfed::fedkit::Registry registry;
  avfed::avionics::RegisterAll(registry);
  return avfed::fedkit::FederateMain(registry, argc, argv);
}
