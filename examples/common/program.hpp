// SPDX-License-Identifier: BSD-3-Clause
// What every program shares: options read with the library's one strict grammar
// (radar_extract/parse_value.hpp) and a main that reports any failure as `program: message`.
#pragma once

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <new>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <radar_extract/error.hpp>
#include <radar_extract/io/interrupt_cleanup.hpp>
#include <radar_extract/io/staged_file.hpp>
#include <radar_extract/parse_value.hpp>

namespace program {

/// A Navtech range resolution override (m per bin). Real radars use 0.04-0.6 m; beyond 2 m a
/// bin is no longer a radar bin but a typo (4.32 for 0.0432).
inline constexpr radar_extract::real_range range_resolution{
    .min = 0.0,
    .max = 2.0,
    .min_open = true,
    .max_reason = "a sanity bound: radars use 0.04-0.6 m"};
/// A range offset override (m): centimetres to a few metres on real radars; large offsets put
/// points at negative ranges or far beyond the scan.
inline constexpr radar_extract::real_range range_offset{
    .min = -10.0, .max = 10.0, .max_reason = "a sanity bound: real offsets are below a few metres"};

/// A range gate end (m): beyond 100 km it is a typo, not a radar range.
inline constexpr radar_extract::real_range range_metres{
    .min = 0.0, .max = 1e5, .max_reason = "a sanity bound, far beyond any radar's range"};

/// A worker thread count (0 = every core): beyond 1024 it is a typo, and each thread costs
/// memory (extract keeps four scans per thread in flight).
inline constexpr radar_extract::count_range thread_count{
    .max = 1024, .max_reason = "a sanity bound: threads of one machine"};

/// A real option read strictly (whole text, range-checked, NaN only where `range` allows it);
/// `value` a double or an std::optional<double> (unset unless given).
template <class T>
requires std::is_same_v<T, double> || std::is_same_v<T, std::optional<double>> CLI::Option*
add_real(CLI::App& app, const std::string& name, T& value, const radar_extract::real_range& range,
         const std::string& help) {
  const std::string flag = name.substr(0, name.find(','));
  return app.add_option_function<std::string>(
      name,
      [&value, flag, range](const std::string& text) {
        value = radar_extract::parse_real(text, flag, range);
      },
      help + " (" + radar_extract::describe(range) + ")");
}

/// A count option: negative values are refused, never wrapped.
template <class T>
CLI::Option* add_count(CLI::App& app, const std::string& name, T& value,
                       const radar_extract::count_range& range, const std::string& help) {
  const std::string flag = name.substr(0, name.find(','));
  return app.add_option_function<std::string>(
      name,
      [&value, flag, range](const std::string& text) {
        value = static_cast<T>(radar_extract::parse_count(text, flag, range));
      },
      help + " (" + radar_extract::describe(range) + ")");
}

/// @brief A text output written through stdio into a staged file
/// (radar_extract/io/staged_file.hpp): the target is replaced only by `commit()`, after every write
/// and the final flush succeeded.
class text_output {
 public:
  explicit text_output(const std::filesystem::path& target)
      : staged_(target), file_(std::fopen(staged_.path().c_str(), "w")) {
    if (file_ == nullptr)
      throw radar_extract::input_error(
          target.string(), std::string("cannot open for writing: ") + std::strerror(errno));
  }
  text_output(const text_output&) = delete;
  text_output& operator=(const text_output&) = delete;
  ~text_output() {
    if (file_ != nullptr) std::fclose(file_);
  }

  /// The stream to write to (fmt::print(out.get(), ...)).
  [[nodiscard]] std::FILE* get() const noexcept { return file_; }

  /// Flushes, checks every write succeeded and moves the file into place.
  void commit() {
    const bool failed = std::fflush(file_) != 0 || std::ferror(file_) != 0;
    const int err = errno;
    const bool close_failed = std::fclose(file_) != 0;
    file_ = nullptr;
    if (failed || close_failed)
      throw radar_extract::input_error(staged_.target().string(),
                                       std::string("write failed: ") + std::strerror(err));
    staged_.commit();
  }

 private:
  radar_extract::io::staged_file staged_;
  std::FILE* file_;
};

/// @brief Parses the command line and runs `body`; any exception (bad option value, bad input,
/// write error, out of memory) becomes `name: message` on stderr and exit code `error_code`.
/// Usage errors keep CLI11's own message and code. SIGINT and SIGTERM (Ctrl-C, a scheduler's
/// time limit) remove the staged outputs before the program ends by the signal
/// (radar_extract/io/interrupt_cleanup.hpp).
template <class Body>
int run(const char* name, CLI::App& app, int argc, char** argv, int error_code, Body&& body) {
  radar_extract::io::interrupt_cleanup::remove_on_interrupt();
  try {
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e);
    }
    return std::forward<Body>(body)();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: out of memory (a parameter asks for more than this machine has)\n",
                 name);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
  } catch (...) {
    std::fprintf(stderr, "%s: unknown error\n", name);
  }
  return error_code;
}

}  // namespace program
