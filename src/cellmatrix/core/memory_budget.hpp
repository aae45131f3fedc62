// The memory one run may use, so that a lattice, a solver or a frame sized by input is refused
// before it is allocated (std::bad_alloc aborted, or the kernel killed the process) with a
// message naming the key and the size. The budget is the machine's available memory
// (MemAvailable of /proc/meminfo) unless `--max-memory` sets it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace cellmatrix {

// The budget in bytes: the one set, else MemAvailable; 0 when neither is known (no check).
std::uint64_t memory_budget_bytes();
void set_memory_budget_bytes(std::uint64_t bytes);

// "12.3 GB", "640 MB", "12 KB", "512 B" (powers of 1000, as `free -h --si` would).
std::string format_bytes(double bytes);

// "8G", "512M", "64k", "1000000" (bytes), with an optional trailing "B"; powers of 1024 for
// the suffixes as in `ulimit`-style sizes. nullopt for anything else.
std::optional<std::uint64_t> parse_bytes(std::string_view text);

}  // namespace cellmatrix
