// Observers: read-only views of the simulation, triggered every k MCS, that write
// measurements and pictures. They never change the state and draw no random numbers, so
// turning one on or off never changes a result.
#pragma once

#include <cstdint>
#include <string_view>

#include "cellmatrix/cpm/hamiltonian.hpp"

namespace cellmatrix {

class CheckpointWriter;
class CheckpointReader;

struct Observation {
  const CpmState& state;
  const Hamiltonian& hamiltonian;
  std::int64_t mcs;  // number of MCS completed
};

class Observer {
 public:
  virtual ~Observer() = default;
  virtual std::string_view name() const = 0;
  virtual void observe(const Observation& observation) = 0;
  // Completes the output (e.g. renames cells.csv.partial to cells.csv).
  virtual void finish() = 0;
  // Checkpoints: what a resumed run needs to continue this observer's output (e.g. the size
  // of a .partial file to truncate back to). None by default.
  virtual void save_state(CheckpointWriter&) const {}
  virtual void load_state(CheckpointReader&) {}
};

// When an observer fires: at MCS 0, every `every` MCS, and at the last MCS. every = 0: never.
struct Trigger {
  std::int64_t every = 0;
  bool fires(std::int64_t mcs, std::int64_t last_mcs) const {
    if (every <= 0) return false;
    return mcs == 0 || mcs % every == 0 || mcs == last_mcs;
  }
};

}  // namespace cellmatrix
