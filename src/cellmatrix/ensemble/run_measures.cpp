#include "cellmatrix/ensemble/run_measures.hpp"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "cellmatrix/io/csv_reader.hpp"

namespace cellmatrix {
namespace {

namespace fs = std::filesystem;

double number_or_nan(const std::string& field) {
  double value = 0;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (error != std::errc() || end != field.data() + field.size()) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return value;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path.string() + "'");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A JSON scalar as a CSV field: integers as integers, floats in the shortest form that reads
// back exactly (the same rule as every other table of cellmatrix).
std::string scalar_field(const nlohmann::json& summary, const char* key) {
  const auto it = summary.find(key);
  if (it == summary.end()) return "";
  if (it->is_number_unsigned()) return fmt::format("{}", it->get<std::uint64_t>());
  if (it->is_number_integer()) return fmt::format("{}", it->get<std::int64_t>());
  if (it->is_number_float()) return fmt::format("{}", it->get<double>());
  if (it->is_boolean()) return it->get<bool>() ? "1" : "0";
  return "";
}

Measure summary_scalar(const char* key) {
  return {key, [key](const RunOutputs& o) { return scalar_field(o.summary, key); }};
}

Measure cell_mean(const char* column) {
  return {fmt::format("mean_{}", column), [column](const RunOutputs& o) {
            const std::optional<double> mean = o.last_cells.mean(column);
            return mean ? fmt::format("{}", *mean) : std::string();
          }};
}

std::vector<Measure> build_measures() {
  std::vector<Measure> measures;
  for (const char* key :
       {"mcs", "cells", "copy_attempts", "copy_attempts_between_cells", "copies_vetoed",
        "copies_accepted", "acceptance_rate", "acceptance_rate_between_cells",
        "accepted_delta_energy", "final_energy_total"}) {
    measures.push_back(summary_scalar(key));
  }
  measures.push_back({"last_sampled_mcs", [](const RunOutputs& o) {
                        return o.last_cells.mcs ? fmt::format("{}", *o.last_cells.mcs)
                                                : std::string();
                      }});
  for (const char* column : {"area_px", "perimeter_px", "length_px", "eccentricity"}) {
    measures.push_back(cell_mean(column));
  }
  return measures;
}

}  // namespace

std::optional<double> LastCellSample::mean(std::string_view column) const {
  const auto it = columns.find(column);
  if (it == columns.end() || it->second.empty()) return std::nullopt;
  double sum = 0;
  for (const double value : it->second) sum += value;
  return sum / static_cast<double>(it->second.size());
}

LastCellSample last_cell_sample(std::string_view text) {
  std::vector<std::string> header;
  std::size_t mcs_column = 0;
  LastCellSample sample;
  while (!text.empty()) {
    const std::size_t end = std::min(text.find('\n'), text.size());
    const std::string_view line = text.substr(0, end);
    text.remove_prefix(std::min(end + 1, text.size()));
    if (line.empty()) continue;
    std::vector<std::string> fields = split_csv_line(line);
    if (header.empty()) {
      header = std::move(fields);
      const auto mcs = std::find(header.begin(), header.end(), "mcs");
      if (mcs == header.end()) throw std::runtime_error("cells.csv has no 'mcs' column");
      mcs_column = static_cast<std::size_t>(mcs - header.begin());
      continue;
    }
    if (fields.size() != header.size()) continue;  // not a row of this table
    const auto mcs = static_cast<std::int64_t>(number_or_nan(fields[mcs_column]));
    if (!sample.mcs || mcs != *sample.mcs) {
      sample.mcs = mcs;
      sample.columns.clear();
    }
    for (std::size_t c = 0; c < header.size(); ++c) {
      sample.columns[header[c]].push_back(number_or_nan(fields[c]));
    }
  }
  return sample;
}

RunOutputs read_run_outputs(const fs::path& folder) {
  RunOutputs outputs;
  try {
    outputs.summary = nlohmann::json::parse(read_text(folder / "summary.json"));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("malformed '" + (folder / "summary.json").string() + "': " + e.what());
  }
  if (fs::exists(folder / "cells.csv")) {
    outputs.last_cells = last_cell_sample(read_text(folder / "cells.csv"));
  }
  return outputs;
}

const std::vector<Measure>& run_measures() {
  static const std::vector<Measure> measures = build_measures();
  return measures;
}

std::vector<std::string> measure_columns() {
  std::vector<std::string> columns;
  for (const Measure& m : run_measures()) columns.push_back(m.column);
  return columns;
}

std::vector<std::string> measure_fields(const RunOutputs& outputs) {
  std::vector<std::string> fields;
  for (const Measure& m : run_measures()) fields.push_back(m.field(outputs));
  return fields;
}

}  // namespace cellmatrix
