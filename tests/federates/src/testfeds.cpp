#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include "avfed/testfeds/oscillator_step.hpp"

namespace avfed::testfeds {

using fedkit::Context;
using fedkit::Core;
using fedkit::StepInfo;
using fedkit::Timing;
namespace t = avfed::msg::test;

void OscillatorStep::Advance(double& x, double& v, double force, double h) const {
  const double c = std::cos(omega * h), s = std::sin(omega * h);
  const double a = force / mass;  // the equilibrium moves to a / omega^2 while f is held
  const double xe = a / (omega * omega);
  const double dx = x - xe;
  x = xe + dx * c + v * s / omega;
  v = -dx * omega * s + v * c;
}

namespace {

// Harmonic oscillator with a force input taken from the previous instant (the feedback edge).
class Oscillator : public Core {
 public:
  explicit Oscillator(Context& ctx)
      : force_(ctx.In<t::Force>(ctx.config().String("force_topic", "force"), Timing::kPreviousInstant)),
        state_(ctx.Out<t::OscillatorState>("oscillator")),
        step_{ctx.config().Number("omega", 2.0), ctx.config().Number("mass", 1.0)},
        x_(ctx.config().Number("x0", 1.0)),
        v_(ctx.config().Number("v0", 0.0)) {
    if (step_.omega <= 0 || step_.mass <= 0) ctx.config().Fail("omega", "omega and mass must be positive");
  }
  void Step(const StepInfo& s) override {
    // The state at this instant, then advance to the next one with the force known now.
    state_.Write({{}, x_, v_});
    const double f = force_.Has() ? force_.Get()->newtons : 0.0;
    step_.Advance(x_, v_, f, s.dt_s);
  }

 private:
  fedkit::Input<t::Force> force_;
  fedkit::Output<t::OscillatorState> state_;
  OscillatorStep step_;
  double x_, v_;
};

// Viscous damper: force = -c v from the oscillator's same-instant state. For the step-watchdog
// tests, `spin_at_s` makes its step at that logical time, or `spin_when_exists` its first step
// after that file appears, busy-loop on the CPU for `spin_ms` (default: for ever) while the
// process's other threads run on. For the launcher's exit timeout, `hang_at_exit_s` makes the
// process sleep that long in the core's destructor, after its last report to the master.
class Damper : public Core {
 public:
  explicit Damper(Context& ctx)
      : state_(ctx.In<t::OscillatorState>("oscillator")),
        force_(ctx.Out<t::Force>("force")),
        c_(ctx.config().Number("damping", 0.1)),
        spin_at_s_(ctx.config().Number("spin_at_s", -1.0)),
        spin_ms_(ctx.config().Number("spin_ms", -1.0)),
        spin_file_(ctx.config().String("spin_when_exists", "")),
        hang_at_exit_s_(ctx.config().Number("hang_at_exit_s", 0)) {}
  ~Damper() override {
    if (hang_at_exit_s_ > 0) std::this_thread::sleep_for(std::chrono::duration<double>(hang_at_exit_s_));
  }
  void Step(const StepInfo& s) override {
    const bool due = (spin_at_s_ >= 0 && s.time_s >= spin_at_s_) ||
                     (!spin_file_.empty() && std::filesystem::exists(spin_file_));
    if (due && !spun_) {
      spun_ = true;
      const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double, std::milli>(spin_ms_);
      volatile std::uint64_t n = 0;
      while (spin_ms_ < 0 || std::chrono::steady_clock::now() < until) n = n + 1;
    }
    force_.Write({{}, -c_ * state_.Value().velocity});
  }

 private:
  fedkit::Input<t::OscillatorState> state_;
  fedkit::Output<t::Force> force_;
  double c_, spin_at_s_, spin_ms_;
  std::string spin_file_;
  double hang_at_exit_s_;
  bool spun_ = false;
};

// Samples the oscillator position at its own (slower) rate.
class Sampler : public Core {
 public:
  explicit Sampler(Context& ctx)
      : state_(ctx.In<t::OscillatorState>("oscillator")), out_(ctx.Out<t::Scalar>("sample")) {}
  void Step(const StepInfo& s) override { out_.Write({{}, state_.Value().position, static_cast<long long>(s.step)}); }

 private:
  fedkit::Input<t::OscillatorState> state_;
  fedkit::Output<t::Scalar> out_;
};

// Seeded Gaussian noise, one draw per step from a counter-based stream.
class Noise : public Core {
 public:
  explicit Noise(Context& ctx)
      : out_(ctx.Out<t::Scalar>(ctx.config().String("topic", "noise"))),
        stream_(ctx.Random("noise")),
        sigma_(ctx.config().Number("sigma", 0.01)) {
    if (sigma_ < 0) ctx.config().Fail("sigma", "must not be negative");
  }
  void Step(const StepInfo& s) override {
    out_.Write({{}, sigma_ * stream_.Gaussian(s.step), static_cast<long long>(s.step)});
  }

 private:
  fedkit::Output<t::Scalar> out_;
  base::RandomStream stream_;
  double sigma_;
};

// Sum of two same-instant scalars (sampler + noise).
class Mixer : public Core {
 public:
  explicit Mixer(Context& ctx)
      : a_(ctx.In<t::Scalar>("sample")), b_(ctx.In<t::Scalar>("noise")), out_(ctx.Out<t::Scalar>("measurement")) {}
  void Step(const StepInfo& s) override {
    out_.Write({{}, a_.Value().value + (b_.Has() ? b_.Get()->value : 0.0), static_cast<long long>(s.step)});
  }

 private:
  fedkit::Input<t::Scalar> a_, b_;
  fedkit::Output<t::Scalar> out_;
};

// Running mean of a scalar topic at a low rate.
class Stats : public Core {
 public:
  explicit Stats(Context& ctx)
      : in_(ctx.In<t::Scalar>(ctx.config().String("input", "measurement"))),
        out_(ctx.Out<t::Scalar>(ctx.config().String("output", "statistics"))),
        step_delay_ms_(ctx.config().Number("step_delay_ms", 0)) {}
  void Step(const StepInfo&) override {
    // A slow consumer for the sink-lag test: wall time only, never its values.
    if (step_delay_ms_ > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(step_delay_ms_));
    if (in_.Has()) {
      sum_ += in_.Get()->value;
      ++n_;
    }
    out_.Write({{}, n_ ? sum_ / static_cast<double>(n_) : 0.0, n_});
  }

 private:
  fedkit::Input<t::Scalar> in_;
  fedkit::Output<t::Scalar> out_;
  double step_delay_ms_;
  double sum_ = 0;
  long long n_ = 0;
};

// Mechanical energy of the oscillator; with damping it must never increase.
class Energy : public Core {
 public:
  explicit Energy(Context& ctx)
      : state_(ctx.In<t::OscillatorState>("oscillator")),
        out_(ctx.Out<t::Scalar>("energy")),
        omega_(ctx.config().Number("omega", 2.0)) {}
  void Step(const StepInfo& s) override {
    const auto& st = state_.Value();
    const double e = 0.5 * st.velocity * st.velocity + 0.5 * omega_ * omega_ * st.position * st.position;
    out_.Write({{}, e, static_cast<long long>(s.step)});
  }

 private:
  fedkit::Input<t::OscillatorState> state_;
  fedkit::Output<t::Scalar> out_;
  double omega_;
};

// Lockstep benchmark member: reads every other member's previous-instant vector.
class AllToAll : public Core {
 public:
  explicit AllToAll(Context& ctx)
      : index_(static_cast<int>(ctx.config().Integer("index"))),
        members_(static_cast<int>(ctx.config().Integer("members"))),
        out_(ctx.Out<t::Vector12>("a2a_" + std::to_string(index_))) {
    for (int k = 0; k < members_; ++k)
      if (k != index_) in_.push_back(ctx.In<t::Vector12>("a2a_" + std::to_string(k), Timing::kPreviousInstant));
    for (int i = 0; i < 12; ++i) v_[i] = index_ + 0.01 * i;
  }
  void Step(const StepInfo&) override {
    double next[12];
    for (int i = 0; i < 12; ++i) {
      next[i] = 0.5 * v_[i] + 0.001 * index_;
      for (const auto& in : in_)
        if (in.Has()) next[i] += 0.1 * in.Get()->values[i];
    }
    t::Vector12 out{};
    for (int i = 0; i < 12; ++i) out.values[i] = v_[i] = next[i];
    out_.Write(out);
  }

 private:
  int index_, members_;
  fedkit::Output<t::Vector12> out_;
  std::vector<fedkit::Input<t::Vector12>> in_;
  double v_[12];
};

// Chain member for the per-layer benchmark: reads its predecessor in the same instant, so a
// chain of N relays is N layers deep.
class Relay : public Core {
 public:
  explicit Relay(Context& ctx)
      : out_(ctx.Out<t::Vector12>(ctx.config().String("output"))), gain_(ctx.config().Number("gain", 0.9)) {
    if (ctx.config().Has("input")) in_.emplace_back(ctx.In<t::Vector12>(ctx.config().String("input")));
    if (ctx.config().Has("feedback"))
      feedback_.emplace_back(ctx.In<t::Vector12>(ctx.config().String("feedback"), Timing::kPreviousInstant));
  }
  void Step(const StepInfo& s) override {
    t::Vector12 out{};
    for (int i = 0; i < 12; ++i)
      out.values[i] = in_.empty() ? std::sin(0.01 * static_cast<double>(s.step) + i) : gain_ * in_[0].Value().values[i];
    if (!feedback_.empty() && feedback_[0].Has())
      for (int i = 0; i < 12; ++i) out.values[i] += 0.05 * feedback_[0].Get()->values[i];
    out_.Write(out);
  }

 private:
  fedkit::Output<t::Vector12> out_;
  std::vector<fedkit::Input<t::Vector12>> in_, feedback_;
  double gain_;
};

}  // namespace

AVFED_REGISTER_FEDERATE(Oscillator, "oscillator");
AVFED_REGISTER_FEDERATE(Damper, "damper");
AVFED_REGISTER_FEDERATE(Sampler, "sampler");
AVFED_REGISTER_FEDERATE(Noise, "noise");
AVFED_REGISTER_FEDERATE(Mixer, "mixer");
AVFED_REGISTER_FEDERATE(Stats, "stats");
AVFED_REGISTER_FEDERATE(Energy, "energy");
AVFED_REGISTER_FEDERATE(AllToAll, "alltoall");
AVFED_REGISTER_FEDERATE(Relay, "relay");

}  // namespace avfed::testfeds
