// SPDX-License-Identifier: BSD-3-Clause
#pragma once

/// @file The three shipped PeakGrouping policies (umbrella header).
#include <radar_extract/cfar/every_bin_grouping.hpp>
#include <radar_extract/cfar/mean_bin_grouping.hpp>
#include <radar_extract/cfar/run_max_grouping.hpp>
