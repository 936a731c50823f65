// bin/avfed-replayer: the replayer federate process.
#include "avfed/fedkit/runner.hpp"
#include "avfed/replayer/replayer.hpp"

int main(int argc, char** argv) {
  avfed::fedkit::Registry registry;
  avfed::replayer::Register(registry);
  return avfed::fedkit::FederateMain(registry, argc, argv);
}
