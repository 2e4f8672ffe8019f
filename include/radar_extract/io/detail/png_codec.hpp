// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// libpng's classic API behind setjmp. Every function that calls libpng sets its own jump
// point and holds only trivially destructible locals, so a longjmp never skips a C++
// destructor; buffers are allocated by the callers between the two decode stages.

#include <csetjmp>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <png.h>

#include <radar_extract/error.hpp>

namespace radar_extract::io::detail {

/// Largest image the readers accept (pixels); far beyond any radar scan, and it keeps a
/// hostile header from asking for gigabytes.
inline constexpr std::size_t max_png_pixels = std::size_t{1} << 28;

/// What the PNG header says.
struct png_header {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  int bit_depth = 0;
  int color_type = 0;
  int interlace = 0;
};

/// libpng state for one decode; the error text is kept in a fixed buffer because a
/// longjmp may happen at any point.
struct png_read_context {
  const unsigned char* data = nullptr;
  std::size_t size = 0;
  std::size_t pos = 0;
  png_structp png = nullptr;
  png_infop info = nullptr;
  char message[200] = {};
};

extern "C" inline void png_codec_error(png_structp png, png_const_charp msg) {
  auto* ctx = static_cast<png_read_context*>(png_get_error_ptr(png));
  if (ctx != nullptr && ctx->message[0] == '\0') {
    std::snprintf(ctx->message, sizeof ctx->message, "%s", msg != nullptr ? msg : "libpng error");
  }
  png_longjmp(png, 1);
}

extern "C" inline void png_codec_warning(png_structp /*png*/, png_const_charp /*msg*/) {}

extern "C" inline void png_codec_read(png_structp png, png_bytep out, png_size_t length) {
  auto* ctx = static_cast<png_read_context*>(png_get_io_ptr(png));
  if (length > ctx->size - ctx->pos) {
    std::snprintf(ctx->message, sizeof ctx->message, "truncated PNG data");
    png_longjmp(png, 1);
  }
  std::memcpy(out, ctx->data + ctx->pos, length);
  ctx->pos += length;
}

/// Stage 1: create the libpng structs and read the header. Returns false with
/// ctx.message set on failure.
inline bool png_read_header(png_read_context& ctx, png_header& header) {
  ctx.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &ctx, png_codec_error, png_codec_warning);
  if (ctx.png == nullptr) {
    std::snprintf(ctx.message, sizeof ctx.message, "cannot initialise libpng");
    return false;
  }
  ctx.info = png_create_info_struct(ctx.png);
  if (ctx.info == nullptr) {
    std::snprintf(ctx.message, sizeof ctx.message, "cannot initialise libpng");
    return false;
  }
  if (setjmp(png_jmpbuf(ctx.png)) != 0) return false;
  png_set_read_fn(ctx.png, &ctx, png_codec_read);
  png_set_user_limits(ctx.png, 0x7fffffffU, 0x7fffffffU);
  png_read_info(ctx.png, ctx.info);
  png_uint_32 w = 0;
  png_uint_32 h = 0;
  int depth = 0;
  int colour = 0;
  int interlace = 0;
  png_get_IHDR(ctx.png, ctx.info, &w, &h, &depth, &colour, &interlace, nullptr, nullptr);
  header = {w, h, depth, colour, interlace};
  return true;
}

/// Stage 2: decode all rows into `rows` (one pointer per row, each `rowbytes` long).
inline bool png_read_pixels(png_read_context& ctx, png_bytepp rows) {
  if (setjmp(png_jmpbuf(ctx.png)) != 0) return false;
  png_set_interlace_handling(ctx.png);
  png_read_update_info(ctx.png, ctx.info);
  png_read_image(ctx.png, rows);
  return true;
}

/// Frees the libpng structs of a read on every path.
struct png_read_guard {
  png_read_context& ctx;
  explicit png_read_guard(png_read_context& c) noexcept : ctx(c) {}
  png_read_guard(const png_read_guard&) = delete;
  png_read_guard& operator=(const png_read_guard&) = delete;
  ~png_read_guard() {
    if (ctx.png != nullptr) {
      png_destroy_read_struct(&ctx.png, ctx.info != nullptr ? &ctx.info : nullptr, nullptr);
    }
  }
};

/// Checks the signature, reads the header, calls `check(header)` (which may throw), then
/// decodes the 8-bit pixels into `pixels` (width*channels*height bytes, row-major).
template <class Check>
png_header decode_png(std::span<const std::byte> bytes, const std::string& name, Check&& check,
                      std::vector<std::uint8_t>& pixels) {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() < 8 || png_sig_cmp(data, 0, 8) != 0) throw input_error(name, "not a PNG file");
  png_read_context ctx;
  ctx.data = data;
  ctx.size = bytes.size();
  png_read_guard guard{ctx};
  png_header header;
  if (!png_read_header(ctx, header)) throw input_error(name, std::string(ctx.message));
  check(header);
  const std::size_t w = header.width;
  const std::size_t h = header.height;
  const std::size_t channels = png_get_channels(ctx.png, ctx.info);
  if (w == 0 || h == 0 || w * h > max_png_pixels) {
    throw input_error(
        name, "image size " + std::to_string(w) + "x" + std::to_string(h) + " is out of range");
  }
  // Deflate expands at most about 1032:1, so a header claiming more pixels than the
  // remaining bytes could hold is truncated data; say so before allocating.
  if (w * h * channels / 1032 > bytes.size()) throw input_error(name, "truncated PNG data");
  const std::size_t row_bytes = w * channels;
  pixels.resize(row_bytes * h);
  std::vector<png_bytep> rows(h);
  for (std::size_t r = 0; r < h; ++r) rows[r] = pixels.data() + r * row_bytes;
  if (!png_read_pixels(ctx, rows.data())) throw input_error(name, std::string(ctx.message));
  return header;
}

/// Reads a whole file into memory (PNG decoding then runs from the buffer).
inline std::vector<std::byte> read_file_bytes(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw input_error(path.string(),
                      std::filesystem::exists(path, ec) ? "not a regular file" : "file not found");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw input_error(path.string(), "cannot open file");
  in.seekg(0, std::ios::end);
  const auto end = in.tellg();
  in.seekg(0, std::ios::beg);
  if (end < 0) throw input_error(path.string(), "cannot read file");
  std::vector<std::byte> bytes(static_cast<std::size_t>(end));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!in) throw input_error(path.string(), "cannot read file");
  return bytes;
}

/// libpng state for one encode.
struct png_write_context {
  std::vector<std::byte>* out = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  char message[200] = {};
};

extern "C" inline void png_codec_write_error(png_structp png, png_const_charp msg) {
  auto* ctx = static_cast<png_write_context*>(png_get_error_ptr(png));
  if (ctx != nullptr && ctx->message[0] == '\0') {
    std::snprintf(ctx->message, sizeof ctx->message, "%s", msg != nullptr ? msg : "libpng error");
  }
  png_longjmp(png, 1);
}

inline bool png_append(png_write_context& ctx, png_bytep data, png_size_t length) noexcept {
  try {
    const auto* first = reinterpret_cast<const std::byte*>(data);
    ctx.out->insert(ctx.out->end(), first, first + length);
    return true;
  } catch (...) {
    return false;
  }
}

extern "C" inline void png_codec_write(png_structp png, png_bytep data, png_size_t length) {
  auto* ctx = static_cast<png_write_context*>(png_get_io_ptr(png));
  if (!png_append(*ctx, data, length)) {
    std::snprintf(ctx->message, sizeof ctx->message, "out of memory while encoding PNG");
    png_longjmp(png, 1);
  }
}

extern "C" inline void png_codec_flush(png_structp /*png*/) {}

inline bool png_encode_rows(png_write_context& ctx, std::uint32_t width, std::uint32_t height,
                            int color_type, png_bytepp rows) {
  ctx.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &ctx, png_codec_write_error,
                                    png_codec_warning);
  if (ctx.png == nullptr) return false;
  ctx.info = png_create_info_struct(ctx.png);
  if (ctx.info == nullptr) return false;
  if (setjmp(png_jmpbuf(ctx.png)) != 0) return false;
  png_set_write_fn(ctx.png, &ctx, png_codec_write, png_codec_flush);
  // Measured on an Oxford scan: level 3 with the SUB filter encodes 3x faster than
  // libpng's defaults (level 6, adaptive filters) and the file is still smaller than the
  // dataset's own PNG; decoding speed is the same.
  png_set_compression_level(ctx.png, 3);
  png_set_filter(ctx.png, 0, PNG_FILTER_SUB);
  png_set_IHDR(ctx.png, ctx.info, width, height, 8, color_type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(ctx.png, ctx.info);
  png_write_image(ctx.png, rows);
  png_write_end(ctx.png, nullptr);
  return true;
}

struct png_write_guard {
  png_write_context& ctx;
  explicit png_write_guard(png_write_context& c) noexcept : ctx(c) {}
  png_write_guard(const png_write_guard&) = delete;
  png_write_guard& operator=(const png_write_guard&) = delete;
  ~png_write_guard() {
    if (ctx.png != nullptr) {
      png_destroy_write_struct(&ctx.png, ctx.info != nullptr ? &ctx.info : nullptr);
    }
  }
};

/// Encodes 8-bit rows (`channels` 1 = grey, 3 = RGB) to PNG bytes.
inline std::vector<std::byte> encode_png(std::uint32_t width, std::uint32_t height,
                                         std::size_t channels, const std::uint8_t* pixels,
                                         const std::string& name) {
  if (width == 0 || height == 0) throw input_error(name, "cannot write an empty image");
  if (width > 0x7fffffffU || height > 0x7fffffffU)
    throw input_error(name, "image too large for PNG");
  std::vector<std::byte> out;
  png_write_context ctx;
  ctx.out = &out;
  png_write_guard guard{ctx};
  const std::size_t row_bytes = std::size_t{width} * channels;
  std::vector<png_bytep> rows(height);
  for (std::size_t r = 0; r < height; ++r) {
    // libpng's row pointers are non-const but it only reads them when writing.
    rows[r] = const_cast<png_bytep>(pixels + r * row_bytes);
  }
  const int colour = channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY;
  if (!png_encode_rows(ctx, width, height, colour, rows.data())) {
    throw input_error(
        name, ctx.message[0] != '\0' ? std::string(ctx.message) : std::string("cannot encode PNG"));
  }
  return out;
}

/// Writes bytes to a file, throwing input_error naming it on failure.
inline void write_file_bytes(const std::filesystem::path& path, std::span<const std::byte> bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw input_error(path.string(), "cannot open file for writing");
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  out.flush();  // a full disk shows here, not silently in the destructor
  if (!out) throw input_error(path.string(), "cannot write file");
}

}  // namespace radar_extract::io::detail
