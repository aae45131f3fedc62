// The complete CPM configuration: the lattice of cell ids and the cell registry, kept
// consistent by one mutator, copy_site(). Energy terms and constraints read it through a
// const reference; only the sampler and the initialisers change it.
#pragma once

#include <cstdint>
#include <vector>

#include "cellmatrix/cells/cell_registry.hpp"
#include "cellmatrix/lattice/lattice.hpp"

namespace cellmatrix {

class CpmState {
 public:
  // perimeter_stencil: the neighbourhood whose unlike pairs count as a cell's perimeter
  // (normally the adhesion neighbourhood).
  CpmState(Lattice lattice, CellRegistry cells, const Neighbourhood& perimeter_stencil);

  const Lattice& lattice() const { return lattice_; }
  const CellRegistry& cells() const { return cells_; }
  CellRegistry& cells() { return cells_; }
  CellId cell_at(SiteIndex i) const { return lattice_.at(i); }

  // σ(target) := new_cell, with area, moments and perimeters updated. target must be real.
  void copy_site(SiteIndex target, CellId new_cell);
  // Adds a new cell of `kind` (see CellRegistry::add_cell).
  CellId add_cell(KindId kind) { return cells_.add_cell(kind); }

  // Incremented by every change, so that samplers with their own caches can tell whether
  // someone else changed the configuration.
  std::uint64_t version() const { return version_; }

  // Recomputes every cell's geometry from the lattice (after bulk edits, and in tests).
  void recount();

  // Checkpoints: lattice, cells and the version counter (samplers compare their own copy of
  // it, so it is restored rather than bumped).
  void save_state(CheckpointWriter& out) const;
  void load_state(CheckpointReader& in);

 private:
  Lattice lattice_;
  CellRegistry cells_;
  std::vector<SiteIndex> perimeter_offsets_;
  std::uint64_t version_ = 0;
};

// Geometry of every cell counted from scratch (the reference for incremental bookkeeping).
std::vector<CellMoments> count_moments(const Lattice& lattice, const CellRegistry& cells,
                                       const Neighbourhood& perimeter_stencil);

}  // namespace cellmatrix
