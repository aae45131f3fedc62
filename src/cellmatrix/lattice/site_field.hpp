// Named, lattice-aligned fields: how components exchange data without knowing each other.
//
// A SiteField<T> holds one value per site in the lattice's padded index space, so a CPM term
// reads `field[attempt.target]` with no index conversion (halo entries are unused; for a halo
// index on a periodic axis use Lattice::real_site first). The substrate writes strains into a
// field; a CPM term reads it; neither knows the other exists. A FieldRegistry owns fields by
// name with stable addresses (terms keep references to the fields they read).
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <typeinfo>
#include <utility>
#include <vector>

#include "cellmatrix/lattice/lattice.hpp"

namespace cellmatrix {

// The index geometry of a lattice, as a value (fields must not point into a Lattice, which may
// move with the state that owns it).
struct LatticeGeometry {
  int width = 0;
  int height = 0;
  int halo = 0;
  explicit LatticeGeometry(const Lattice& lattice)
      : width(lattice.width()), height(lattice.height()), halo(lattice.halo()) {}
  int stride() const { return width + 2 * halo; }
  std::size_t padded_size() const {
    return static_cast<std::size_t>(stride()) * static_cast<std::size_t>(height + 2 * halo);
  }
  SiteIndex index(int x, int y) const { return (y + halo) * stride() + (x + halo); }
};

class FieldBase {
 public:
  virtual ~FieldBase() = default;
  virtual const std::type_info& value_type() const = 0;
  // The values as raw bytes (padded storage, halo included), for checkpoints: a field of any
  // element type is saved and restored without knowing the type.
  virtual std::size_t value_size() const = 0;
  virtual std::span<const std::byte> raw_bytes() const = 0;
  virtual std::span<std::byte> raw_bytes() = 0;

  // Readers declare themselves (FieldRegistry::read), so that a producer can skip work that
  // nobody reads (the substrate's stresses cost as much as its strains). The producer's hook
  // runs once, when the first reader declares itself: a field produced before its first reader
  // arrived (a substrate solved once at build) is then brought up to date.
  bool is_read() const { return read_; }
  void mark_read() const {
    if (read_) return;
    read_ = true;
    if (on_first_read_) on_first_read_();
  }
  void set_on_first_read(std::function<void()> hook) { on_first_read_ = std::move(hook); }

 private:
  mutable bool read_ = false;
  std::function<void()> on_first_read_;
};

template <class T>
class SiteField final : public FieldBase {
  static_assert(std::is_trivially_copyable_v<T>, "field values are saved as raw bytes");

 public:
  SiteField(const LatticeGeometry& geometry, T initial)
      : geometry_(geometry), values_(geometry.padded_size(), initial) {}
  const std::type_info& value_type() const override { return typeid(T); }
  std::size_t value_size() const override { return sizeof(T); }
  std::span<const std::byte> raw_bytes() const override { return std::as_bytes(values()); }
  std::span<std::byte> raw_bytes() override { return std::as_writable_bytes(values()); }

  T& operator[](SiteIndex i) { return values_[static_cast<std::size_t>(i)]; }
  const T& operator[](SiteIndex i) const { return values_[static_cast<std::size_t>(i)]; }
  T& at(int x, int y) { return (*this)[geometry_.index(x, y)]; }
  const T& at(int x, int y) const { return (*this)[geometry_.index(x, y)]; }
  const LatticeGeometry& geometry() const { return geometry_; }
  std::span<const T> values() const { return values_; }
  std::span<T> values() { return values_; }

  // Σ over the real sites, row by row (an amount: a latent pool, a matrix density).
  T real_sum() const {
    T total{};
    for (int y = 0; y < geometry_.height; ++y)
      for (int x = 0; x < geometry_.width; ++x) total += at(x, y);
    return total;
  }

  // Row-major copy of the real sites (x + y·width), for output.
  std::vector<T> snapshot() const {
    std::vector<T> out;
    out.reserve(static_cast<std::size_t>(geometry_.width) * geometry_.height);
    for (int y = 0; y < geometry_.height; ++y)
      for (int x = 0; x < geometry_.width; ++x) out.push_back(at(x, y));
    return out;
  }

 private:
  LatticeGeometry geometry_;
  std::vector<T> values_;
};

class FieldRegistry {
 public:
  template <class T>
  SiteField<T>& add(const std::string& name, const LatticeGeometry& geometry, T initial = T{}) {
    if (fields_.count(name)) throw std::logic_error("field '" + name + "' exists already");
    auto field = std::make_unique<SiteField<T>>(geometry, initial);
    SiteField<T>& ref = *field;
    fields_.emplace(name, std::move(field));
    return ref;
  }
  template <class T>
  SiteField<T>& get(const std::string& name) const {
    const auto it = fields_.find(name);
    if (it == fields_.end()) throw std::logic_error("no field '" + name + "'");
    auto* typed = dynamic_cast<SiteField<T>*>(it->second.get());
    if (typed == nullptr) throw std::logic_error("field '" + name + "' has another type");
    return *typed;
  }
  // A reader's access: as get(), and the field is marked as read (FieldBase::mark_read).
  // Terms, yields, phases and observers that read a field take it this way; its producer
  // uses get().
  template <class T>
  const SiteField<T>& read(const std::string& name) const {
    const SiteField<T>& field = get<T>(name);
    field.mark_read();
    return field;
  }
  bool has(const std::string& name) const { return fields_.count(name) > 0; }
  // Every field by name, in name order (for checkpoints).
  const std::map<std::string, std::unique_ptr<FieldBase>>& entries() const { return fields_; }

 private:
  std::map<std::string, std::unique_ptr<FieldBase>> fields_;
};

}  // namespace cellmatrix
