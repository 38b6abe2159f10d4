// SPDX-License-Identifier: Apache-2.0
#pragma once
// Drives a Core with hand-written readings, a step at a time.

#include "sdh/core.hpp"

namespace sdh::test {

inline Contact pad_contact(double force_n, double along_mm = 20.0) {
  return Contact{.present = true, .force_n = force_n, .along_mm = along_mm, .texels = 4};
}

/// Both fingers at the same joint angles face each other symmetrically across x = 33 mm.
inline OpposedJoints symmetric(double proximal_deg, double distal_deg) {
  const FingerJoints q{deg_to_rad(proximal_deg), deg_to_rad(distal_deg)};
  return {q, q};
}

/// The shipped parameters without the carry grip, for tests of the configured band and of slips:
/// the rig's pad forces do not answer a squeeze, so the carry grip would squeeze every grasp on
/// to max_squeeze_mm.
inline CoreConfig without_carry_grip() {
  CoreConfig config;
  config.params.carry_force_n = 0.0;
  return config;
}

struct Rig {
  explicit Rig(const CoreConfig& c = CoreConfig{}) : config(c), core(config) { in.joints = symmetric(5.0, 5.0); }

  Outputs step(Command command = Command::none, double dt_s = 0.01) {
    in.time_s += dt_s;
    in.command = command;
    last = core.step(in);
    return last;
  }
  /// Steps without a command for `duration_s`; returns the last output.
  Outputs run_for(double duration_s, double dt_s = 0.01) {
    for (double t = 0.0; t < duration_s - 1e-9; t += dt_s) step(Command::none, dt_s);
    return last;
  }
  void touch(double force_n, double along_mm = 20.0) {
    in.contacts = {pad_contact(force_n, along_mm), pad_contact(force_n, along_mm)};
  }
  void release() { in.contacts = {}; }

  /// close, then both pads feel `force_n` at `along_mm`: the core is in S_grasp.
  void grasp(double force_n = 2.5, double along_mm = 20.0) {
    step(Command::close);
    touch(force_n, along_mm);
    step();
  }

  CoreConfig config;
  Core core;
  Inputs in{};
  Outputs last{};
};

}  // namespace sdh::test
