#include "cellmatrix/core/memory_budget.hpp"

#include <atomic>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <string>

namespace cellmatrix {
namespace {

std::atomic<std::uint64_t> g_budget{0};  // 0: not set

std::uint64_t available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::uint64_t kilobytes = 0;
  std::string unit;
  while (in >> key >> kilobytes >> unit) {
    if (key == "MemAvailable:") return kilobytes * 1024;
  }
  return 0;
}

}  // namespace

std::uint64_t memory_budget_bytes() {
  const std::uint64_t set = g_budget.load();
  return set > 0 ? set : available_memory_bytes();
}

void set_memory_budget_bytes(std::uint64_t bytes) {
  g_budget.store(bytes);
}

std::string format_bytes(double bytes) {
  const char* units[] = {"B", "KB", "MB", "GB", "TB", "PB"};
  int unit = 0;
  while (bytes >= 1000 && unit < 5) {
    bytes /= 1000;
    ++unit;
  }
  char text[32];
  std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.3g %s", bytes, units[unit]);
  return text;
}

std::optional<std::uint64_t> parse_bytes(std::string_view text) {
  if (!text.empty() && (text.back() == 'B' || text.back() == 'b')) text.remove_suffix(1);
  std::uint64_t scale = 1;
  if (!text.empty() && std::isalpha(static_cast<unsigned char>(text.back()))) {
    // k, m, g, t: 2^10, 2^20, 2^30, 2^40.
    constexpr std::string_view kSuffixes = "kmgt";
    const std::size_t power =
        kSuffixes.find(static_cast<char>(std::tolower(static_cast<unsigned char>(text.back()))));
    if (power == std::string_view::npos) return std::nullopt;
    scale = std::uint64_t{1} << (10 * (power + 1));
    text.remove_suffix(1);
  }
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() || value == 0) {
    return std::nullopt;
  }
  if (value > UINT64_MAX / scale) return std::nullopt;
  return value * scale;
}

}  // namespace cellmatrix
