// SPDX-License-Identifier: BSD-3-Clause
// The processor-in-the-loop host link in one include (host only, POSIX):
// targets (QEMU, serial port) and the controller that talks to them.
#pragma once

#include "fingersmc/pil/pil_controller.hpp"
#include "fingersmc/pil/qemu_target.hpp"
#include "fingersmc/pil/serial_target.hpp"
