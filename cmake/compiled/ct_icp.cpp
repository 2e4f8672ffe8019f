// SPDX-License-Identifier: BSD-3-Clause
// ct_icp's registration compiled once for the project's own odometry targets
// (cmake/radar_extract_compiled.cmake); compiled with RADAR_EXTRACT_SEPARATE_CT_ICP, so the
// bodies below are the program's one (non-inline) definition.
#include <radar_extract/odometry/ct_icp/registration.hpp>
