// One CPM copy attempt: σ(source) would be copied into the target site.
//
// The source cell gains the target site, the target cell loses it. `source` may be a halo
// index on a periodic axis (use Lattice::real_site() before indexing a per-site field);
// `target` is always a real site. (dx, dy) = source − target is the copy direction v_m up
// to normalisation (thesis eq. 2.8, 3.2: only its square enters).
#pragma once

#include "cellmatrix/core/ids.hpp"

namespace cellmatrix {

struct CopyAttempt {
  SiteIndex source = 0;
  SiteIndex target = 0;
  CellId source_cell = 0;
  CellId target_cell = 0;
  int dx = 0;
  int dy = 0;

  bool is_extension() const { return source_cell != kMediumCell; }   // a cell gains a site
  bool is_retraction() const { return target_cell != kMediumCell; }  // a cell loses a site
};

}  // namespace cellmatrix
