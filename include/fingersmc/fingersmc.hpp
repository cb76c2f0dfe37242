// SPDX-License-Identifier: BSD-3-Clause
// Umbrella header of the header-only core (fingersmc::core): Eigen only, no
// heap, no exceptions. It never includes the host-only sim/ or io/ headers,
// so a firmware build can include it.
#pragma once

#include "fingersmc/computed_torque.hpp"
#include "fingersmc/controllers.hpp"
#include "fingersmc/dynamics.hpp"
#include "fingersmc/filter.hpp"
#include "fingersmc/kinematics.hpp"
#include "fingersmc/model.hpp"
#include "fingersmc/model_sliding_mode.hpp"
#include "fingersmc/params.hpp"
#include "fingersmc/pid.hpp"
#include "fingersmc/reference.hpp"
#include "fingersmc/safety.hpp"
#include "fingersmc/sliding_mode.hpp"
#include "fingersmc/spd_solve.hpp"
#include "fingersmc/status.hpp"
#include "fingersmc/tendons.hpp"
#include "fingersmc/trig.hpp"
#include "fingersmc/types.hpp"
