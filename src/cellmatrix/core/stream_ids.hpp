// Every random stream id in one place, so no two components ever share a stream.
#pragma once

#include <cstdint>

namespace cellmatrix {

enum class StreamId : std::uint32_t {
  kMetropolis = 1,   // copy attempts; substream = MCS
  kInitialiser = 2,  // initial configuration; substream = initialiser index
  kAdhesion = 3,     // focal-adhesion seeding; substream = MCS (initial seeding: 2⁶⁴ − 1)
  kStatisticalTest = 99,
};

inline constexpr std::uint32_t stream_number(StreamId id) {
  return static_cast<std::uint32_t>(id);
}

}  // namespace cellmatrix
