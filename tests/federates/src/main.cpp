// bin/avfed-test-federate: hosts every test-only federate kind.
#include "avfed/fedkit/runner.hpp"
#include "avfed/testfeds/register.hpp"

int main(int argc, char** argv) {
  avfed::fedkit::Registry registry;
  avfed::testfeds::RegisterAll(registry);
  return avfed::fedkit::FederateMain(registry, argc, argv);
}
