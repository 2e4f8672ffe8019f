// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <atomic>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>

#include <unistd.h>

#include <radar_extract/error.hpp>
#include <radar_extract/eval/study_unit.hpp>
#include <radar_extract/eval/unit_result.hpp>

namespace radar_extract::eval {

/// @brief A folder of unit results, one file per unit named by `study_unit::file_name()`.
/// Each file is written to a temporary name in the same folder and renamed into place, so a
/// result is either complete or absent: an interrupted run leaves no half-written result, and
/// several processes (threads, array jobs) can fill the same store.
class result_store {
 public:
  explicit result_store(std::filesystem::path folder) : folder_(std::move(folder)) {
    std::error_code ec;
    std::filesystem::create_directories(folder_, ec);
    if (ec) throw input_error(folder_.string(), "cannot create the result folder: " + ec.message());
  }

  [[nodiscard]] const std::filesystem::path& folder() const noexcept { return folder_; }
  [[nodiscard]] std::filesystem::path path_of(const study_unit& unit) const {
    return folder_ / unit.file_name();
  }

  /// What the store holds under a unit's file name.
  struct entry {
    enum class state {
      absent,   ///< nothing, or another unit's result (a hash collision)
      current,  ///< this unit's result, computed by this code: reuse it
      stale,    ///< this unit's result from other code or an older format: recompute it
    };
    state status = state::absent;
    std::optional<unit_result> result;  ///< when current
    std::string why;                    ///< when stale: the file and what differs
  };

  /// Looks `unit` up. A result of the same unit with another code fingerprint, or a file of an
  /// older format (0.1.x: keyed on the library version only), is stale, never reused; an
  /// unreadable or truncated file of the current format throws input_error naming it.
  [[nodiscard]] entry lookup(const study_unit& unit) const {
    const auto path = path_of(unit);
    std::ifstream in(path, std::ios::binary);
    if (!in) return {};
    std::ostringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    const std::string first = s.substr(0, s.find('\n'));
    constexpr std::string_view family = "radar_extract unit result v";
    if (first.rfind(family, 0) == 0 && first != unit_result::format_line)
      return {entry::state::stale, std::nullopt,
              path.string() + ": format '" + first +
                  "' (no code fingerprint), this build writes '" +
                  std::string(unit_result::format_line) + "'"};
    unit_result r = unit_result::parse(s, path.string());
    if (r.key == unit.key()) return {entry::state::current, std::move(r), {}};
    const std::string same_unit = unit.identity() + "|code=";
    if (r.key.rfind(same_unit, 0) == 0)
      return {entry::state::stale, std::nullopt,
              path.string() + ": computed by other code (code=" + r.key.substr(same_unit.size()) +
                  ", this build code=" + unit.code_version + ")"};
    return {};
  }

  /// The stored result of `unit`, or nothing when it was never finished or is stale (see
  /// `lookup`). A file under the unit's name whose key differs (a hash collision) counts as
  /// absent; an unreadable or truncated file throws input_error naming it.
  [[nodiscard]] std::optional<unit_result> load(const study_unit& unit) const {
    entry e = lookup(unit);
    if (e.status != entry::state::current) return std::nullopt;
    return std::move(e.result);
  }
  /// Whether `unit` has a stored result.
  [[nodiscard]] bool contains(const study_unit& unit) const { return load(unit).has_value(); }

  /// Stores `result` (whose key must be `unit.key()`) atomically.
  void save(const study_unit& unit, const unit_result& result) const {
    if (result.key != unit.key())
      throw input_error("eval::result_store::save", "the result's key is not the unit's");
    const auto path = path_of(unit);
    static std::atomic<unsigned> counter{0};
    const auto tmp = folder_ / ("." + unit.file_name() + ".tmp-" + std::to_string(::getpid()) +
                                "-" + std::to_string(counter.fetch_add(1)));
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) throw input_error(tmp.string(), "cannot write");
      const std::string text = result.to_text();
      out.write(text.data(), static_cast<std::streamsize>(text.size()));
      out.flush();
      if (!out) throw input_error(tmp.string(), "write failed (disk full?)");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
      std::filesystem::remove(tmp, ec);
      throw input_error(path.string(), "cannot rename the finished result into place");
    }
  }

 private:
  std::filesystem::path folder_;
};

}  // namespace radar_extract::eval
