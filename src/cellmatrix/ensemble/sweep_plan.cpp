#include "cellmatrix/ensemble/sweep_plan.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "cellmatrix/core/error.hpp"

namespace cellmatrix {
namespace {

constexpr char kVaryOption[] = "--vary";

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

// Splits at the commas that are not inside [...], {...}, "..." or '...'.
std::vector<std::string> split_top_level(const std::string& text) {
  std::vector<std::string> parts(1);
  int depth = 0;
  char quote = 0;
  for (const char c : text) {
    if (quote != 0) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == ',' && depth == 0) {
      parts.emplace_back();
      continue;
    }
    parts.back() += c;
  }
  return parts;
}

}  // namespace

VariedKey parse_varied_key(const std::string& text) {
  const auto equals = text.find('=');
  if (equals == std::string::npos) {
    throw InputError(kVaryOption, 0, "", "expected KEY=v1,v2,..., got '" + text + "'");
  }
  VariedKey varied{trimmed(text.substr(0, equals)), {}};
  if (varied.key.empty()) {
    throw InputError(kVaryOption, 0, "", "empty key in '" + text + "'");
  }
  for (const std::string& part : split_top_level(text.substr(equals + 1))) {
    std::string value = trimmed(part);
    if (value.empty()) {
      throw InputError(kVaryOption, 0, varied.key,
                       "empty value in '" + text + "' (values are separated by commas)");
    }
    varied.values.push_back(std::move(value));
  }
  return varied;
}

SweepPlan::SweepPlan(std::vector<VariedKey> varied, int replicates)
    : varied_(std::move(varied)), replicates_(replicates) {
  if (replicates_ < 1) {
    throw InputError(kVaryOption, 0, "", "--replicates must be at least 1");
  }
  if (static_cast<std::size_t>(replicates_) > kMaxRuns) {
    throw InputError(kVaryOption, 0, "", fmt::format("more than {} runs in one sweep", kMaxRuns));
  }
  for (std::size_t i = 0; i < varied_.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (varied_[i].key == varied_[j].key) {
        throw InputError(kVaryOption, 0, varied_[i].key,
                         "key '" + varied_[i].key + "' is varied twice");
      }
    }
    // Checked before multiplying, so the count cannot overflow.
    if (point_count_ * varied_[i].values.size() * static_cast<std::size_t>(replicates_) >
        kMaxRuns) {
      throw InputError(kVaryOption, 0, varied_[i].key,
                       fmt::format("more than {} runs in one sweep", kMaxRuns));
    }
    point_count_ *= varied_[i].values.size();
  }
  if (run_count() > kMaxRuns) {
    throw InputError(kVaryOption, 0, "", fmt::format("more than {} runs in one sweep", kMaxRuns));
  }
}

std::vector<std::size_t> SweepPlan::value_indices(std::size_t point) const {
  std::vector<std::size_t> indices(varied_.size());
  for (std::size_t k = varied_.size(); k-- > 0;) {
    indices[k] = point % varied_[k].values.size();
    point /= varied_[k].values.size();
  }
  return indices;
}

std::vector<std::string> SweepPlan::values(std::size_t point) const {
  const std::vector<std::size_t> indices = value_indices(point);
  std::vector<std::string> texts;
  for (std::size_t k = 0; k < varied_.size(); ++k) texts.push_back(varied_[k].values[indices[k]]);
  return texts;
}

std::vector<std::string> SweepPlan::overrides(std::size_t point) const {
  const std::vector<std::string> texts = values(point);
  std::vector<std::string> result;
  for (std::size_t k = 0; k < varied_.size(); ++k)
    result.push_back(varied_[k].key + "=" + texts[k]);
  return result;
}

std::uint64_t run_seed(std::uint64_t scenario_seed, std::size_t run_index) {
  constexpr std::uint64_t kMask = (std::uint64_t{1} << 63) - 1;
  std::uint64_t x = (scenario_seed + (run_index + 1) * 0x9E3779B97F4A7C15ull) & kMask;
  x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull) & kMask;
  x = ((x ^ (x >> 27)) * 0x94D049BB133111EBull) & kMask;
  return x ^ (x >> 31);
}

std::string run_folder_name(std::size_t run_index) {
  return fmt::format("run_{:06d}", run_index);
}

}  // namespace cellmatrix
