// Cell–cell contacts (thesis §2.2, fig. 2.4E): two cells are in contact when a site of one is
// a Moore (8-)neighbour of a site of the other, across a periodic boundary too.
//
// contact_pairs() lists the pairs of one frame; contact_events() follows pairs through a time
// series of frames: a contact event is a maximal run of consecutive frames in which the pair
// is in contact, and its duration is the number of those frames times the sampling interval
// (frames every MCS: a pair in contact in 5 frames has a duration of 5 MCS). The number of
// contacts made in fig. 2.4E is the number of events.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "cellmatrix/core/ids.hpp"
#include "cellmatrix/lattice/lattice.hpp"

namespace cellmatrix::morphometry {

struct ContactPair {
  CellId first = 0;  // first < second
  CellId second = 0;
  std::int64_t site_pairs = 0;  // Moore-adjacent (site of first, site of second) pairs
  friend bool operator==(const ContactPair&, const ContactPair&) = default;
};

// Every pair of cells in contact, sorted by (first, second).
std::vector<ContactPair> contact_pairs(const Lattice& lattice);

// Number of distinct contact partners per cell, indexed by CellId (size cell_count).
std::vector<int> contact_counts(std::span<const ContactPair> pairs, CellId cell_count);

struct ContactFrame {
  std::int64_t mcs = 0;
  std::vector<ContactPair> pairs;  // as contact_pairs() gives them
};

struct ContactEvent {
  CellId first = 0;
  CellId second = 0;
  std::int64_t first_mcs = 0;  // first frame of the run
  std::int64_t last_mcs = 0;   // last frame of the run
  std::int64_t duration_mcs = 0;
  bool open_at_start = false;  // in contact in the first frame: the start is not seen
  bool open_at_end = false;    // still in contact in the last frame: the end is not seen
};

// Contact events of frames sampled at a constant interval (throws std::invalid_argument
// otherwise), sorted by (first, second, first_mcs).
std::vector<ContactEvent> contact_events(std::span<const ContactFrame> frames);

}  // namespace cellmatrix::morphometry
