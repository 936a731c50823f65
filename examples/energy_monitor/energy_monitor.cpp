// An out-of-tree federate: the helicopter's specific energy (energy height), published on its own
// IDL type. Same instant as the helicopter, no state: the rate comes from the helicopter's own
// acceleration, d/dt (h + V^2/2g) = h' + (V . a) / g.
#include "avfed/example/energy.hpp"  // generated from idl/avfed/example/energy.idl
#include "avfed/fedkit/core.hpp"
#include "avfed/helicopter.hpp"  // the installed helicopter's output type

namespace {

using namespace avfed;

class EnergyMonitor : public fedkit::Core {
 public:
  explicit EnergyMonitor(fedkit::Context& ctx)
      : helicopter_(ctx.In<msg::HelicopterOutput>(ctx.config().String("input", "helicopter"))),
        energy_(ctx.Out<msg::example::EnergyState>(ctx.config().String("output", "energy"))),
        g_(ctx.config().Number("gravity_mps2", 9.80665)) {}

  void Step(const fedkit::StepInfo&) override {
    const msg::HelicopterOutput& h = helicopter_.Value();
    const double* v = h.velocity_ned_mps;
    const double* a = h.acceleration_ned_mps2;
    const double speed2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    msg::example::EnergyState e{};
    e.height_m = -h.altitude_down_m;
    e.groundspeed_mps = std::sqrt(v[0] * v[0] + v[1] * v[1]);
    e.energy_height_m = e.height_m + speed2 / (2 * g_);
    e.energy_height_rate_mps = -v[2] + (v[0] * a[0] + v[1] * a[1] + v[2] * a[2]) / g_;
    energy_.Write(e);
  }

 private:
  fedkit::Input<msg::HelicopterOutput> helicopter_;
  fedkit::Output<msg::example::EnergyState> energy_;
  double g_;
};

AVFED_REGISTER_FEDERATE(EnergyMonitor, "energy_monitor");

}  // namespace
