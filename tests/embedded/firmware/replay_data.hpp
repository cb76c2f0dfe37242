// SPDX-License-Identifier: BSD-3-Clause
// The replay's inputs, generated on the host by tests/embedded/replay_tool
// (generate): per sample k of the default scenario (spec 7) the measured
// state and the reference at t_k, rounded to float.
#pragma once

struct ReplayInput {
  float theta_rad[3];         ///< measured th(t_k)
  float omega_rad_s[3];       ///< measured th'(t_k)
  float ref_theta_rad[3];     ///< th_r(t_k)
  float ref_omega_rad_s[3];   ///< th_r'(t_k)
  float ref_alpha_rad_s2[3];  ///< th_r''(t_k)
};

extern const int kReplaySampleCount;
extern const ReplayInput kReplayInputs[];
