// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <unistd.h>

#include <radar_extract/error.hpp>
#include <radar_extract/io/interrupt_cleanup.hpp>

namespace radar_extract::io {

/// @brief An output written in full before it replaces the target: writers fill `path()` (a
/// temporary file beside the target), `commit()` renames it into place. Until then the target
/// keeps its old content; a staged file never committed is removed by the destructor, so a
/// failed run leaves neither a half-written nor an emptied output.
///
/// The temporary file is created by the constructor, so an unwritable folder fails before any
/// work. A target that exists and is not a regular file (`/dev/null`, `/dev/full`, a FIFO)
/// cannot be renamed over: it is staged in the system's temporary folder and copied to the
/// target on commit, with every write checked (`/dev/full` reports "No space left on device").
/// A program that called `interrupt_cleanup::remove_on_interrupt()` also loses the temporary
/// file when SIGINT or SIGTERM stops it (io/interrupt_cleanup.hpp).
class staged_file {
 public:
  explicit staged_file(std::filesystem::path target) : target_(std::move(target)) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const auto status = fs::status(target_, ec);
    if (fs::is_directory(status))
      throw input_error(target_.string(), "is a folder; expected a file name");
    copy_on_commit_ = fs::exists(status) && !fs::is_regular_file(status);
    fs::path folder = copy_on_commit_ ? fs::temp_directory_path() : target_.parent_path();
    if (folder.empty()) folder = ".";
    if (!fs::is_directory(folder, ec))
      throw input_error(target_.string(),
                        "its folder " + folder.string() +
                            (fs::exists(folder, ec) ? " is not a folder" : " does not exist"));
    static std::atomic<unsigned> counter{0};
    const std::string name = "." + target_.filename().string() + ".partial-" +
                             std::to_string(::getpid()) + "-" + std::to_string(counter++) +
                             target_.extension().string();
    temp_ = folder / name;
    on_interrupt_.emplace(temp_);  // before the file exists: no moment it could be left behind
    std::FILE* f = std::fopen(temp_.c_str(), "wb");
    if (f == nullptr)
      throw input_error(target_.string(),
                        "cannot create a file in " + folder.string() + ": " + std::strerror(errno));
    std::fclose(f);
  }
  staged_file(const staged_file&) = delete;
  staged_file& operator=(const staged_file&) = delete;
  ~staged_file() {
    if (!committed_) {
      std::error_code ec;
      std::filesystem::remove(temp_, ec);
    }
  }

  /// Where writers write (a temporary file until `commit()`).
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return temp_; }
  /// The final name.
  [[nodiscard]] const std::filesystem::path& target() const noexcept { return target_; }

  /// Moves the written file into place; throws input_error naming the target on failure.
  void commit() {
    if (committed_) return;
    if (copy_on_commit_) {
      copy_to_target();
      std::error_code ec;
      std::filesystem::remove(temp_, ec);
    } else {
      std::error_code ec;
      std::filesystem::rename(temp_, target_, ec);
      if (ec)
        throw input_error(target_.string(),
                          "cannot move the written file into place: " + ec.message());
    }
    committed_ = true;
  }

 private:
  void copy_to_target() const {
    std::FILE* in = std::fopen(temp_.c_str(), "rb");
    if (in == nullptr)
      throw input_error(temp_.string(), std::string("cannot read back: ") + std::strerror(errno));
    std::FILE* out = std::fopen(target_.c_str(), "wb");
    if (out == nullptr) {
      const int err = errno;
      std::fclose(in);
      throw input_error(target_.string(), std::string("cannot open: ") + std::strerror(err));
    }
    std::vector<char> chunk(1 << 16);
    int err = 0;
    for (std::size_t n = 0; err == 0 && (n = std::fread(chunk.data(), 1, chunk.size(), in)) > 0;)
      if (std::fwrite(chunk.data(), 1, n, out) != n) err = errno;
    if (err == 0 && std::ferror(in) != 0) err = EIO;
    if (std::fflush(out) != 0 && err == 0) err = errno;
    if (std::fclose(out) != 0 && err == 0) err = errno;
    std::fclose(in);
    if (err != 0)
      throw input_error(target_.string(), std::string("write failed: ") + std::strerror(err));
  }

  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool copy_on_commit_ = false;
  bool committed_ = false;
  // Declared last: released after the destructor removed the file (or commit moved it).
  std::optional<interrupt_cleanup> on_interrupt_;
};

}  // namespace radar_extract::io
