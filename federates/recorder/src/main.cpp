// bin/avfed-recorder: the recorder federate process.
#include "avfed/fedkit/runner.hpp"
#include "avfed/recorder/recorder.hpp"

int main(int argc, char** argv) {
  avfed::fedkit::Registry registry;
  avfed::recorder::Register(registry);
  return avfed::fedkit::FederateMain(registry, argc, argv);
}
