// Test-only federates with known answers (a damped oscillator integrated exactly, seeded noise,
// samplers at other rates) that exercise the federation core before the avionics modules exist.
#pragma once
#include "avfed/fedkit/core.hpp"
#include "avfed/testfed.hpp"

namespace avfed::testfeds {

// x'' = -omega^2 x + f/m over one step of length h with f held constant (zero-order hold):
// the exact solution of the linear ODE (no integration error), used by the oscillator core.
struct OscillatorStep {
  double omega, mass;
  void Advance(double& x, double& v, double force, double h) const;
};

}  // namespace avfed::testfeds
