// Identifiers shared by every layer.
//
// CellId: the CPM spin σ; 0 is the medium (the uncovered substrate / ECM).
// KindId: the cell type τ(σ); kind 0 is always the medium.
// SiteIndex: index of a site in the lattice's padded storage (see lattice/lattice.hpp).
#pragma once

#include <cstdint>

namespace cellmatrix {

using CellId = std::uint32_t;
using KindId = std::uint16_t;
using SiteIndex = std::int32_t;

inline constexpr CellId kMediumCell = 0;
inline constexpr KindId kMediumKind = 0;
// Value held by halo sites beyond a wall: not a cell, never copied, no neighbour.
inline constexpr CellId kOutsideLattice = 0xFFFFFFFFu;

}  // namespace cellmatrix
