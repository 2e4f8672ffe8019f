// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace radar_extract::eval {

/// 64-bit FNV-1a of `text` (stable across platforms and runs; file names, fingerprints).
[[nodiscard]] constexpr std::uint64_t fnv1a64(std::string_view text,
                                              std::uint64_t hash = 0xcbf29ce484222325ULL) noexcept {
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

/// @brief One work unit of a study: one extractor with fully resolved parameters over one
/// sequence of one dataset version, computed by one build of the code. Its key names the
/// result it produces, so a stored result is reused exactly when all five agree (a changed
/// parameter, sequence, simulator output or code gives a new key and the unit runs again).
struct study_unit {
  std::string extractor;        ///< registry name
  std::string parameters;       ///< every parameter's value, "key=value,..." in registry order
  std::string sequence;         ///< sequence name
  std::string dataset_version;  ///< fingerprint of the sequence's data (and library version)
  /// Fingerprint of the code and build that compute the result (the study program's is a hash
  /// of the library's headers, its own sources, the compiler and flags: docs/study.md).
  std::string code_version;

  /// "extractor|parameters|sequence|dataset_version": which unit this is, whatever computes it.
  [[nodiscard]] std::string identity() const {
    return extractor + "|" + parameters + "|" + sequence + "|" + dataset_version;
  }
  /// "identity|code=code_version": the result store's key.
  [[nodiscard]] std::string key() const { return identity() + "|code=" + code_version; }
  /// A file name for this unit's result: readable prefix plus the identity's hash. Not the
  /// key's: a result computed by other code sits under the same name, so the store can tell it
  /// is stale and the new result replaces it.
  [[nodiscard]] std::string file_name() const {
    std::string prefix = sequence + "_" + extractor;
    for (char& c : prefix)
      if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
            c == '-' || c == '_'))
        c = '_';
    char hash[24];
    std::snprintf(hash, sizeof hash, "%016llx",
                  static_cast<unsigned long long>(fnv1a64(identity())));
    return prefix + "_" + hash + ".unit";
  }
};

}  // namespace radar_extract::eval
