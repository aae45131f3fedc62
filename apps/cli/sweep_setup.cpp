#include "sweep_setup.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "cellmatrix/core/checkpoint_archive.hpp"
#include "cellmatrix/core/validate.hpp"
#include "cellmatrix/ensemble/run_measures.hpp"
#include "cellmatrix/io/atomic_file.hpp"
#include "run_folder.hpp"

namespace cellmatrix::cli {
namespace {

namespace fs = std::filesystem;

constexpr char kManifestName[] = "sweep.json";
constexpr int kManifestFormat = 1;

std::optional<std::int64_t> mcs_option(const SweepOptions& o) {
  if (o.mcs < 0) return std::nullopt;
  return o.mcs;
}

std::string joined(const std::vector<std::string>& texts, const char* separator) {
  std::string text;
  for (const std::string& t : texts) text += (text.empty() ? "" : separator) + t;
  return text;
}

// The text of a file as read; a missing file is the loader's error to report.
std::string file_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// An input error as the user reads it: a --set/--vary value needs no pseudo file name, an
// error inside the scenario file keeps its file and line.
std::string described(const InputError& e) {
  return e.file() == kOverrideFile ? std::string(e.what()) : e.located_message();
}

Scenario load_with(const SweepOptions& o, const std::vector<std::string>& extra) {
  ScenarioOptions options{o.overrides, std::nullopt, mcs_option(o)};
  options.overrides.insert(options.overrides.end(), extra.begin(), extra.end());
  return load_scenario(o.scenario, options);
}

// The keys --vary may not take: the sweep owns the seeds, and a key both set and varied would
// have two values.
void check_varied_keys(const SweepOptions& o, const SweepPlan& plan) {
  for (const VariedKey& v : plan.varied()) {
    if (v.key == "simulation.seed") {
      throw SweepError(2,
                       "--vary simulation.seed: every run's seed derives from simulation.seed "
                       "and the run index; use --replicates (and --set simulation.seed=N for "
                       "another set of seeds)");
    }
    for (const std::string& text : o.overrides) {
      if (parse_override(text).path == v.key) {
        throw SweepError(2, "--vary " + v.key + ": the key is also given with --set");
      }
    }
  }
}

// The scenario with --set alone, then each varied value alone, so that an error names its value.
Scenario check_values(const SweepOptions& o, const SweepPlan& plan) {
  Scenario base = [&] {
    try {
      return load_with(o, {});
    } catch (const InputError& e) {
      throw SweepError(2, e.located_message());
    }
  }();
  for (const VariedKey& v : plan.varied()) {
    for (const std::string& value : v.values) {
      const std::string text = v.key + "=" + value;
      try {
        load_with(o, {text});
      } catch (const InputError& e) {
        throw SweepError(2, "--vary " + text + ": " + described(e));
      }
    }
  }
  return base;
}

// Every combination, loaded and built as its runs will be (the build finds semantic errors,
// e.g. an unknown kind). Returns each point's run-folder scenario.toml table (with the base
// seed, without provenance).
std::vector<toml::table> check_points(const SweepOptions& o, const SweepPlan& plan) {
  std::vector<toml::table> resolved;
  for (std::size_t p = 0; p < plan.point_count(); ++p) {
    const std::vector<std::string> overrides = plan.overrides(p);
    try {
      const Scenario scenario = load_with(o, overrides);
      build_simulation(scenario);
      resolved.push_back(run_folder_scenario(scenario));
    } catch (const InputError& e) {
      if (overrides.empty()) throw SweepError(2, e.located_message());
      throw SweepError(2, "--vary " + joined(overrides, " ") + ": " + described(e));
    }
  }
  return resolved;
}

// A hash of this very executable: runs of one sweep must come from one binary (same seed,
// scenario and binary give the same bits; another build may not). Empty where the executable
// cannot be read.
std::string binary_hash() {
  static const std::string hash = [] {
    const std::string bytes = file_text("/proc/self/exe");
    return bytes.empty() ? std::string() : content_hash(bytes);
  }();
  return hash;
}

nlohmann::json manifest(const SweepOptions& o, const SweepPlan& plan) {
  nlohmann::json vary = nlohmann::json::array();
  for (const VariedKey& v : plan.varied()) vary.push_back({{"key", v.key}, {"values", v.values}});
  return {{"format", kManifestFormat},
          {"scenario_file", o.scenario},
          {"scenario_text", file_text(o.scenario)},
          {"set", o.overrides},
          {"mcs", o.mcs < 0 ? nlohmann::json() : nlohmann::json(o.mcs)},
          {"vary", vary},
          {"replicates", plan.replicates()},
          {"runs", plan.run_count()},
          {"binary", binary_hash()}};
}

// What of the sweep in DIR differs from the one asked for, or "" if nothing.
std::string manifest_difference(const nlohmann::json& found, const nlohmann::json& wanted) {
  if (found.value("format", 0) != kManifestFormat) return "an unknown sweep.json format";
  if (found.value("scenario_text", "") != wanted["scenario_text"]) {
    return "a different scenario (" + found.value("scenario_file", std::string("?")) + ")";
  }
  if (found.value("set", nlohmann::json()) != wanted["set"]) return "different --set values";
  if (found.value("mcs", nlohmann::json()) != wanted["mcs"]) return "a different --mcs";
  if (found.value("vary", nlohmann::json()) != wanted["vary"]) return "a different --vary set";
  if (found.value("replicates", nlohmann::json()) != wanted["replicates"]) {
    return "a different --replicates";
  }
  // Folders written before the binary was recorded have no "binary" and are taken as they are.
  const std::string binary = found.value("binary", std::string());
  if (!binary.empty() && !wanted["binary"].get<std::string>().empty() &&
      binary != wanted["binary"]) {
    return "runs made by another cellmatrix binary (hash " + binary + ", this one " +
           wanted["binary"].get<std::string>() +
           "): resume it with the binary that started it (a frozen copy of its build), or "
           "start again (figures: reproduce.py --fresh)";
  }
  return "";
}

// The temporary files (write_file_atomically: NAME.tmp.PID) of the folder's own files that a
// killed sweep left behind. Only called under the folder's lock, so none is being written.
void remove_stale_temporaries(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    for (const char* own : {"runs.csv.tmp.", "summary.csv.tmp.", "sweep.json.tmp."}) {
      if (name.starts_with(own)) fs::remove(entry.path());
    }
  }
}

// An absent or empty folder, or what a sweep killed before it wrote sweep.json left: an empty
// runs/ and sweep.lock.
bool holds_nothing_yet(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    const bool empty_runs = name == "runs" && entry.is_directory() && fs::is_empty(entry.path());
    if (!empty_runs && name != "sweep.lock") return false;
  }
  return true;
}

// Creates DIR with its sweep.json and locks it, or checks that DIR holds this very sweep.
std::shared_ptr<const SweepLock> open_sweep_folder(const fs::path& dir,
                                                   const nlohmann::json& wanted) {
  const fs::path path = dir / kManifestName;
  if (fs::exists(path)) {
    auto lock = std::make_shared<const SweepLock>(dir);
    nlohmann::json found;
    try {
      found = nlohmann::json::parse(file_text(path));
    } catch (const nlohmann::json::exception& e) {
      throw SweepError(2, path.string() + ": malformed: " + e.what());
    }
    if (const std::string difference = manifest_difference(found, wanted); !difference.empty()) {
      throw SweepError(2, dir.string() + " holds a sweep of " + difference +
                              "; use another --out, or delete it to start again");
    }
    remove_stale_temporaries(dir);
    return lock;
  }
  if (fs::exists(dir) && !holds_nothing_yet(dir)) {
    throw SweepError(2, dir.string() + " exists and is not a sweep folder (no " + kManifestName +
                            "); use another --out");
  }
  fs::create_directories(dir / "runs");
  auto lock = std::make_shared<const SweepLock>(dir);
  write_file_atomically(path, wanted.dump(2) + "\n");
  return lock;
}

toml::table with_seed(toml::table resolved, std::uint64_t seed) {
  if (toml::table* simulation = resolved["simulation"].as_table()) {
    simulation->insert_or_assign("seed", static_cast<std::int64_t>(seed));
  }
  return resolved;
}

// The record of a finished run of the expected seed and scenario, or none.
std::optional<RunRecord> finished_run(const SweepSpec& spec, std::size_t run,
                                      const toml::table& point_resolved) {
  const fs::path folder = spec.run_folder(run);
  if (!fs::exists(folder / "summary.json")) return std::nullopt;
  try {
    RunOutputs outputs = read_run_outputs(folder);
    if (outputs.summary.value("seed", std::uint64_t{0}) != spec.seed(run)) return std::nullopt;
    toml::table written = toml::parse_file((folder / "scenario.toml").string());
    written.erase("provenance");
    if (written != with_seed(point_resolved, spec.seed(run))) return std::nullopt;
    // A run killed between its summary.json and its end left its lock file: take the lock
    // (free, as the sweep's own lock keeps other sweeps out) and so remove the file.
    if (fs::exists(folder / "run.lock")) {
      const RunLock stale(folder);
    }
    return RunRecord{run, RunStatus::kDone, outputs.summary.value("wall_time_s", 0.0),
                     measure_fields(outputs)};
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable: redo it
  }
}

}  // namespace

SweepLock::SweepLock(const fs::path& dir) {
  const fs::path path = dir / "sweep.lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0666);
  if (fd_ < 0) throw SweepError(1, "cannot create " + path.string());
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw SweepError(2, dir.string() + " is in use by another sweep (" + path.string() +
                            " is locked); wait for it, or use another --out");
  }
}

SweepLock::~SweepLock() {
  ::close(fd_);  // releases the lock
}

SweepPlan sweep_plan(const SweepOptions& o) {
  try {
    std::vector<VariedKey> varied;
    for (const std::string& text : o.vary) varied.push_back(parse_varied_key(text));
    return SweepPlan(std::move(varied), o.replicates);
  } catch (const InputError& e) {
    throw SweepError(2, e.located_message());
  }
}

PreparedSweep prepare_sweep(const SweepOptions& o) {
  SweepPlan plan = sweep_plan(o);
  const Scenario base = check_values(o, plan);  // also checks that every --set parses
  check_varied_keys(o, plan);
  const std::vector<toml::table> resolved = check_points(o, plan);
  PreparedSweep sweep{
      nullptr,
      {o.scenario, o.overrides, mcs_option(o), plan, base.seed(), o.out, o.checkpoint_every},
      {},
      {}};
  try {
    sweep.lock = open_sweep_folder(o.out, manifest(o, plan));
    for (std::size_t run = 0; run < plan.run_count(); ++run) {
      std::optional<RunRecord> done = finished_run(sweep.spec, run, resolved[plan.point_of(run)]);
      if (!done) sweep.to_run.push_back(run);
      sweep.records.push_back(done ? std::move(*done)
                                   : RunRecord{run, RunStatus::kPending, {}, {}});
    }
  } catch (const std::filesystem::filesystem_error& e) {
    throw SweepError(1, e.what());
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const SweepError*>(&e) != nullptr) throw;
    throw SweepError(1, e.what());
  }
  return sweep;
}

void announce_sweep(const PreparedSweep& sweep, int jobs, int ranks, bool quiet) {
  if (quiet) return;
  const SweepPlan& plan = sweep.spec.plan;
  std::fprintf(stderr,
               "cellmatrix sweep: %zu runs (%zu combinations × %d replicates), %zu finished "
               "before, %zu to run on %d thread%s × %d process%s\n",
               plan.run_count(), plan.point_count(), plan.replicates(),
               plan.run_count() - sweep.to_run.size(), sweep.to_run.size(), jobs,
               jobs == 1 ? "" : "s", ranks, ranks == 1 ? "" : "es");
}

int finish_sweep(const PreparedSweep& sweep, SweepLedger& ledger) {
  try {
    ledger.finish();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  const std::size_t failed = ledger.count(RunStatus::kFailed);
  const std::size_t pending = ledger.count(RunStatus::kPending);
  if (failed + pending == 0) {
    std::printf("outputs: %s\n", sweep.spec.dir.string().c_str());
    return 0;
  }
  // The failed runs by folder (each holds its own error in the sweep's log and runs.csv), the
  // first few by name: "outputs:" is printed only for a complete sweep.
  std::string listed;
  const std::vector<std::size_t> runs = ledger.runs_with(RunStatus::kFailed);
  constexpr std::size_t kListed = 10;
  for (std::size_t i = 0; i < runs.size() && i < kListed; ++i) {
    listed += (listed.empty() ? "" : ", ") + run_folder_name(runs[i]);
  }
  if (runs.size() > kListed) listed += ", ...";
  std::fprintf(stderr,
               "error: %zu of %zu runs failed%s%s (%s); run the same command again to redo them\n",
               failed + pending, sweep.spec.plan.run_count(), listed.empty() ? "" : ": ",
               listed.c_str(), (sweep.spec.dir / "runs.csv").string().c_str());
  return 1;
}

}  // namespace cellmatrix::cli
