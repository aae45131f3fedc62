// The two tables of a sweep folder, rewritten (atomically, by the caller) as runs finish:
//
//   runs.csv     run,<varied key>...,replicate,seed,status,wall_time_s
//                one row per run of the plan; status pending | done | failed; wall_time_s
//                (setup + run, s) empty while pending
//   summary.csv  run,<varied key>...,replicate,seed,<measure>...
//                one row per finished (done) run, measures from run_measures.hpp
//
// Rows are in run order. The varied values are written as given on the command line. Only
// runs.csv holds wall times, so summary.csv is the same bytes whatever the thread or rank
// count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cellmatrix/ensemble/sweep_plan.hpp"

namespace cellmatrix {

enum class RunStatus { kPending, kDone, kFailed };

std::string_view status_name(RunStatus status);

struct RunRecord {
  std::size_t run = 0;
  RunStatus status = RunStatus::kPending;
  std::optional<double> wall_time_s;
  std::vector<std::string> measures;  // summary.csv fields of a done run, one per measure
};

// `seeds` and `records` hold one entry per run of `plan`, in run order.
std::string runs_csv(const SweepPlan& plan, std::span<const std::uint64_t> seeds,
                     std::span<const RunRecord> records);
std::string summary_csv(const SweepPlan& plan, std::span<const std::uint64_t> seeds,
                        std::span<const RunRecord> records,
                        std::span<const std::string> measure_columns);

// A record as one JSON text and back (MPI messages); every value survives exactly.
std::string record_to_message(const RunRecord& record);
RunRecord record_from_message(std::string_view message);  // throws std::runtime_error

}  // namespace cellmatrix
