#include "cellmatrix/ensemble/run_table.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "cellmatrix/io/csv_writer.hpp"

namespace cellmatrix {
namespace {

void append_row(fmt::memory_buffer& out, std::span<const CsvValue> values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out.push_back(',');
    values[i].append_to(out);
  }
  out.push_back('\n');
}

void append_row(fmt::memory_buffer& out, const std::vector<std::string>& texts) {
  const std::vector<CsvValue> values(texts.begin(), texts.end());
  append_row(out, values);
}

// run, the varied values, replicate, seed: the leading columns of both tables.
std::vector<std::string> run_header(const SweepPlan& plan) {
  std::vector<std::string> header{"run"};
  for (const VariedKey& v : plan.varied()) header.push_back(v.key);
  header.push_back("replicate");
  header.push_back("seed");
  return header;
}

std::vector<std::string> run_fields(const SweepPlan& plan, std::size_t run, std::uint64_t seed) {
  std::vector<std::string> fields{fmt::format("{}", run)};
  for (std::string& value : plan.values(plan.point_of(run))) fields.push_back(std::move(value));
  fields.push_back(fmt::format("{}", plan.replicate_of(run)));
  fields.push_back(fmt::format("{}", seed));
  return fields;
}

RunStatus status_from_name(std::string_view name) {
  for (const RunStatus s : {RunStatus::kPending, RunStatus::kDone, RunStatus::kFailed}) {
    if (status_name(s) == name) return s;
  }
  throw std::runtime_error(fmt::format("unknown run status '{}'", name));
}

}  // namespace

std::string_view status_name(RunStatus status) {
  switch (status) {
    case RunStatus::kPending:
      return "pending";
    case RunStatus::kDone:
      return "done";
    case RunStatus::kFailed:
      return "failed";
  }
  return "pending";
}

std::string runs_csv(const SweepPlan& plan, std::span<const std::uint64_t> seeds,
                     std::span<const RunRecord> records) {
  fmt::memory_buffer out;
  std::vector<std::string> header = run_header(plan);
  header.push_back("status");
  header.push_back("wall_time_s");
  append_row(out, header);
  for (const RunRecord& r : records) {
    std::vector<std::string> fields = run_fields(plan, r.run, seeds[r.run]);
    fields.emplace_back(status_name(r.status));
    fields.push_back(r.wall_time_s ? fmt::format("{:.3f}", *r.wall_time_s) : "");
    append_row(out, fields);
  }
  return fmt::to_string(out);
}

std::string summary_csv(const SweepPlan& plan, std::span<const std::uint64_t> seeds,
                        std::span<const RunRecord> records,
                        std::span<const std::string> measure_columns) {
  fmt::memory_buffer out;
  std::vector<std::string> header = run_header(plan);
  header.insert(header.end(), measure_columns.begin(), measure_columns.end());
  append_row(out, header);
  for (const RunRecord& r : records) {
    if (r.status != RunStatus::kDone) continue;
    std::vector<std::string> fields = run_fields(plan, r.run, seeds[r.run]);
    fields.insert(fields.end(), r.measures.begin(), r.measures.end());
    fields.resize(header.size());  // a record from an older measure list: empty fields
    append_row(out, fields);
  }
  return fmt::to_string(out);
}

std::string record_to_message(const RunRecord& record) {
  nlohmann::json j;
  j["run"] = record.run;
  j["status"] = status_name(record.status);
  j["wall_time_s"] = record.wall_time_s ? nlohmann::json(*record.wall_time_s) : nlohmann::json();
  j["measures"] = record.measures;
  return j.dump();
}

RunRecord record_from_message(std::string_view message) {
  try {
    const nlohmann::json j = nlohmann::json::parse(message);
    RunRecord record;
    record.run = j.at("run").get<std::size_t>();
    record.status = status_from_name(j.at("status").get<std::string>());
    if (!j.at("wall_time_s").is_null()) record.wall_time_s = j["wall_time_s"].get<double>();
    record.measures = j.at("measures").get<std::vector<std::string>>();
    return record;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("malformed run record: ") + e.what());
  }
}

}  // namespace cellmatrix
