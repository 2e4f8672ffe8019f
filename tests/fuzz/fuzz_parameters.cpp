// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the one strict grammar of numbers, counts and booleans
// (radar_extract/parse_value.hpp) and the extractor parameter tables built on it. The first byte
// picks the range and the extractor, the rest is the text. Only input_error may escape; what the
// readers accept must be in range and read exactly as strtod / strtoull read it; any extractor
// the registry builds from KEY=VALUE lines must run on a small scan.
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include <radar_extract/error.hpp>
#include <radar_extract/extractors/registry.hpp>
#include <radar_extract/parse_value.hpp>

namespace rx = radar_extract;

namespace {

void check_real(std::string_view text, unsigned selector) {
  const rx::real_range ranges[] = {rx::any_finite,
                                   rx::positive,
                                   rx::non_negative,
                                   {.min = 0.0, .max = 1.0, .min_open = true, .max_open = true},
                                   {.min = 0.0, .nan_means = "unset"},
                                   {.min = -10.0, .max = 10.0, .max_reason = "a bound"}};
  const auto& r = ranges[selector % 6U];
  double v = 0.0;
  try {
    v = rx::parse_real(text, "x", r);
  } catch (const rx::input_error&) {
    return;
  }
  if (!rx::contains(r, v)) std::abort();
  const std::string s(text);
  char* end = nullptr;
  const double ref = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) std::abort();  // accepted text strtod does not read whole
  if (!(ref == v || (std::isnan(ref) && std::isnan(v)))) std::abort();
}

void check_count(std::string_view text, unsigned selector) {
  const rx::count_range r{.min = selector % 3U, .max = selector % 2U ? 1000U : UINT64_MAX};
  std::uint64_t n = 0;
  try {
    n = rx::parse_count(text, "n", r);
  } catch (const rx::input_error&) {
    return;
  }
  if (n < r.min || n > r.max) std::abort();
  const std::string s(text);
  for (std::size_t i = s[0] == '+' ? 1 : 0; i < s.size(); ++i)
    if (s[i] < '0' || s[i] > '9') std::abort();  // only digits are a count
  errno = 0;
  char* end = nullptr;
  if (std::strtoull(s.c_str(), &end, 10) != n || errno != 0) std::abort();
}

void check_extractor(std::string_view text, unsigned selector) {
  std::vector<std::string> pairs;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t stop = std::min(text.find('\n', start), text.size());
    if (stop > start) pairs.emplace_back(text.substr(start, stop - start));
    start = stop + 1;
  }
  const auto& reg = rx::extractors::registry::builtin();
  const auto names = reg.names();
  const char* presets[] = {"", "paper-F1", "paper-F2", "defaults"};
  try {
    const auto values = rx::extractors::parse_key_values(pairs);
    const auto x = rx::extractors::make_extractor(names[selector % names.size()],
                                                  presets[(selector / 16U) % 4U], values);
    // A small scan: a ramp with a few strong bins, 8 azimuths of 300 bins at 0.25 m.
    static const rx::polar_scan<std::uint8_t> scan = [] {
      rx::polar_scan<std::uint8_t> s(8, 300, 0.25, 0.0);
      for (std::size_t a = 0; a < 8; ++a) {
        for (std::size_t j = 0; j < 300; ++j) s.at(a, j) = static_cast<std::uint8_t>((j * 7) % 61);
        s.at(a, 40 + 20 * a) = 220;
      }
      return s;
    }();
    (void)rx::extract(x, scan.view());
  } catch (const rx::input_error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2 || size > 4096) return 0;
  const unsigned selector = data[0];
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  check_real(text, selector);
  check_count(text, selector);
  try {
    (void)rx::parse_bool(text, "b");
  } catch (const rx::input_error&) {
  }
  check_extractor(text, selector);
  return 0;
}
