// A parameter sweep: the Cartesian product of varied scenario values × replicates, each run
// with its own seed derived from the scenario seed.
//
// Run order (fixed, it decides every run's index, folder and seed): the first varied key
// changes slowest, the last one fastest, and replicates are innermost, so for
// `--vary a=1,2 --vary b=x,y --replicates 2` the runs are
//   0: a=1 b=x r0   1: a=1 b=x r1   2: a=1 b=y r0   3: a=1 b=y r1   4: a=2 b=x r0 ...
// Point p (one combination of varied values) holds runs p·R … p·R + R − 1.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace cellmatrix {

struct VariedKey {
  std::string key;                  // dotted scenario key, as for --set
  std::vector<std::string> values;  // value texts (TOML literals or bare words), in order
};

// Parses one `--vary KEY=v1,v2,...` text. Values are separated by commas outside brackets,
// braces and quotes, so arrays and inline tables can be varied: `init.0.center=[10,10],[20,20]`.
// Throws InputError("--vary", 0, KEY, ...) for a text without '=', an empty key or an empty
// value.
VariedKey parse_varied_key(const std::string& text);

class SweepPlan {
 public:
  // Throws InputError("--vary", ...) for a key given twice, fewer than one replicate or more
  // than kMaxRuns runs.
  SweepPlan(std::vector<VariedKey> varied, int replicates);

  static constexpr std::size_t kMaxRuns = 1'000'000;  // the folder names have 6 digits

  const std::vector<VariedKey>& varied() const { return varied_; }
  int replicates() const { return replicates_; }
  std::size_t point_count() const { return point_count_; }
  std::size_t run_count() const { return point_count_ * static_cast<std::size_t>(replicates_); }

  std::size_t point_of(std::size_t run) const {
    return run / static_cast<std::size_t>(replicates_);
  }
  int replicate_of(std::size_t run) const {
    return static_cast<int>(run % static_cast<std::size_t>(replicates_));
  }
  // The value index of every varied key at `point`, in key order.
  std::vector<std::size_t> value_indices(std::size_t point) const;
  // The value texts of every varied key at `point`, in key order.
  std::vector<std::string> values(std::size_t point) const;
  // "KEY=value" override texts of `point`, in key order (applied after the --set ones).
  std::vector<std::string> overrides(std::size_t point) const;

 private:
  std::vector<VariedKey> varied_;
  int replicates_;
  std::size_t point_count_ = 1;
};

// The seed of run `run_index` of a sweep whose scenario seed is `scenario_seed`:
// SplitMix64's increment-and-mix step (Steele, Lea & Flood, OOPSLA 2014) computed modulo 2^63,
//   x = scenario_seed + (run_index + 1)·0x9E3779B97F4A7C15
//   x = (x ^ (x >> 30))·0xBF58476D1CE4E5B9;  x = (x ^ (x >> 27))·0x94D049BB133111EB;
//   seed = x ^ (x >> 31)                      (every operation modulo 2^63)
// Every step is a bijection of [0, 2^63) (adding; an odd multiplier; a right xorshift), so the
// runs of one sweep never share a seed, consecutive indices give unrelated seeds, and every
// seed is a valid non-negative TOML integer (simulation.seed).
std::uint64_t run_seed(std::uint64_t scenario_seed, std::size_t run_index);

// The run's folder name under DIR/runs/: "run_000017".
std::string run_folder_name(std::size_t run_index);

}  // namespace cellmatrix
