// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include <radar_extract/concepts.hpp>
#include <radar_extract/point_cloud.hpp>
#include <radar_extract/polar_scan.hpp>

namespace radar_extract::extractors {

/// @brief Type-erased extractor for programs and configuration files: wraps any type that is
/// an `Extractor` for both 8-bit and float scans behind one small virtual interface. Copies
/// share the (immutable) wrapped extractor. The compile-time types stay the primary API; this
/// costs one virtual call per scan.
class any_extractor {
 public:
  any_extractor() = default;

  /// Wraps `x`; `name` is what `name()` reports (e.g. the registry name).
  template <class X>
    requires Extractor<X, std::uint8_t> && Extractor<X, float>
  explicit any_extractor(X x, std::string name = {})
      : self_(std::make_shared<model<X>>(std::move(x))), name_(std::move(name)) {}

  /// Appends the points of an 8-bit scan. Throws std::logic_error when empty.
  void extract(const polar_scan_view<std::uint8_t>& scan, point_cloud& out) const {
    require().extract_bytes(scan, out);
  }
  /// Appends the points of a float scan. Throws std::logic_error when empty.
  void extract(const polar_scan_view<float>& scan, point_cloud& out) const {
    require().extract_floats(scan, out);
  }

  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] bool empty() const noexcept { return self_ == nullptr; }
  /// The wrapped object when it is an X, else nullptr.
  template <class X>
  [[nodiscard]] const X* target() const noexcept {
    const auto* m = dynamic_cast<const model<X>*>(self_.get());
    return m != nullptr ? &m->x : nullptr;
  }

 private:
  struct concept_t {
    concept_t() = default;
    concept_t(const concept_t&) = delete;
    concept_t& operator=(const concept_t&) = delete;
    virtual ~concept_t() = default;
    virtual void extract_bytes(const polar_scan_view<std::uint8_t>&, point_cloud&) const = 0;
    virtual void extract_floats(const polar_scan_view<float>&, point_cloud&) const = 0;
  };
  template <class X>
  struct model final : concept_t {
    explicit model(X v) : x(std::move(v)) {}
    void extract_bytes(const polar_scan_view<std::uint8_t>& s, point_cloud& o) const override {
      x.extract(s, o);
    }
    void extract_floats(const polar_scan_view<float>& s, point_cloud& o) const override {
      x.extract(s, o);
    }
    X x;
  };
  [[nodiscard]] const concept_t& require() const {
    if (!self_) throw std::logic_error("any_extractor: empty (no extractor wrapped)");
    return *self_;
  }
  std::shared_ptr<const concept_t> self_;
  std::string name_;
};

static_assert(Extractor<any_extractor, std::uint8_t> && Extractor<any_extractor, float>);

}  // namespace radar_extract::extractors
