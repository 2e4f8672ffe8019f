// SPDX-License-Identifier: BSD-3-Clause
// The library's reimplementations of the authors' OpenCV numerics against OpenCV itself, on
// the same inputs (OpenCV is a test-only dependency).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <doctest/doctest.h>
#include <opencv2/core.hpp>

#include <radar_extract/cfar/detail/authors_power.hpp>

namespace detail = radar_extract::cfar::detail;

namespace {

/// cv::exp dispatches by CPU: our reimplementation is of the AVX2 (FMA) path.
bool opencv_uses_fma_path() {
  return cv::checkHardwareSupport(CV_CPU_AVX2) && cv::checkHardwareSupport(CV_CPU_FMA3);
}

}  // namespace

TEST_CASE("opencv_exp32f equals cv::exp bit for bit") {
  if (!opencv_uses_fma_path()) {
    MESSAGE("SKIPPED: this CPU has no AVX2+FMA3, so cv::exp takes another code path");
    return;
  }
  // A long contiguous row takes cv::exp's vector path, as the authors' whole-scan Mat does.
  constexpr int n = 1 << 18;
  cv::Mat x(1, n, CV_32F);
  for (int i = 0; i < n; ++i) x.at<float>(i) = -90.0F + 180.0F * static_cast<float>(i) / n;
  cv::Mat y;
  cv::exp(x, y);
  int mismatches = 0;
  for (int i = 0; i < n; ++i) {
    const float ours = detail::opencv_exp32f(x.at<float>(i));
    if (ours != y.at<float>(i) && mismatches++ < 5)
      MESSAGE("x = " << x.at<float>(i) << ": ours " << ours << ", cv::exp " << y.at<float>(i));
  }
  CHECK(mismatches == 0);
  // It is not std::exp: the last bit differs for a share of the inputs.
  int differ_from_std = 0;
  for (int i = 0; i < n; i += 7)
    differ_from_std += detail::opencv_exp32f(x.at<float>(i)) != std::exp(x.at<float>(i));
  CHECK(differ_from_std > 0);
}

TEST_CASE("the authors' square-law powers equal their OpenCV pipeline on every byte") {
  if (!opencv_uses_fma_path()) {
    MESSAGE("SKIPPED: this CPU has no AVX2+FMA3, so cv::exp takes another code path");
    return;
  }
  // The authors: z = float(b) / 255 per pixel, Mat * float(255/20 ln 10), cv::exp, cv::pow 2.
  constexpr int reps = 64;  // a long Mat, as a whole scan
  cv::Mat z(1, 256 * reps, CV_32F);
  for (int i = 0; i < z.cols; ++i) z.at<float>(i) = static_cast<float>(i % 256) / 255.0F;
  const auto factor = static_cast<float>(255.0 / 20.0 * std::log(10.0));
  cv::Mat w = z * static_cast<double>(factor);  // OpenCV scales by a double, as for the authors
  cv::exp(w, w);
  cv::pow(w, 2, w);
  const auto& table = detail::authors_square_law_powers();
  int mismatches = 0;
  for (int i = 0; i < z.cols; ++i) {
    const float ours = table[static_cast<std::size_t>(i % 256)];
    if (ours != w.at<float>(i) && mismatches++ < 5)
      MESSAGE("byte " << i % 256 << ": ours " << ours << ", OpenCV " << w.at<float>(i));
  }
  CHECK(mismatches == 0);
  // They decide the ties at T = 1000 (30 byte steps) unlike the exact powers: at some levels
  // the authors' float threshold is above the CUT, at others not.
  int above = 0;
  int below = 0;
  for (std::size_t b = 30; b < 256; ++b) {
    const auto thres = static_cast<float>(1000.0 * static_cast<double>(table[b - 30]));
    above += table[b] > thres;
    below += !(table[b] > thres);
  }
  CHECK(above > 0);
  CHECK(below > 0);
}
