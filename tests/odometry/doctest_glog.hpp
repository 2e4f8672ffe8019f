// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Ceres pulls in glog, whose CHECK aborts the process; include glog first (its include guard
// then keeps later includes from redefining CHECK) and give CHECK back to doctest.
#include <doctest/doctest.h>
#include <glog/logging.h>
#undef CHECK
#define CHECK DOCTEST_CHECK
