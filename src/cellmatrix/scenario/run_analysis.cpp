#include "cellmatrix/scenario/run_analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "cellmatrix/analysis/metrics_observer.hpp"
#include "cellmatrix/core/validate.hpp"
#include "cellmatrix/io/atomic_file.hpp"
#include "cellmatrix/io/csv_reader.hpp"
#include "cellmatrix/morphometry/alignment.hpp"
#include "cellmatrix/morphometry/contacts.hpp"
#include "cellmatrix/morphometry/motility.hpp"
#include "cellmatrix/morphometry/orientation.hpp"
#include "cellmatrix/scenario/nodal_section.hpp"
#include "cellmatrix/scenario/outputs_section.hpp"
#include "cellmatrix/scenario/scenario.hpp"

namespace cellmatrix {

namespace fs = std::filesystem;
namespace mm = cellmatrix::morphometry;
using nlohmann::json;

namespace {

// Bad input about a file (or folder) of the run: exit 2, "error: FILE: message".
InputError file_error(const fs::path& file, const std::string& message) {
  return InputError(file.string(), 0, "", message);
}

// --measures: every name a measure of a lattice (not H_cum, which no lattice holds), none
// twice.
void check_analysis_measures(const std::vector<std::string>& asked) {
  std::vector<std::string> known = metric_names();
  std::erase(known, std::string(kCumulativeEnergyMetric));
  for (std::size_t i = 0; i < asked.size(); ++i) {
    const std::string& name = asked[i];
    std::string message;
    if (name == kCumulativeEnergyMetric) {
      message =
          "H_cum is the sampler's ledger, not a measure of a lattice: analysis.json takes it "
          "from metrics.csv";
    } else if (std::count(asked.begin(), asked.begin() + static_cast<std::ptrdiff_t>(i), name) >
               0) {
      message = "measure '" + name + "' is listed twice";
    } else if (std::find(known.begin(), known.end(), name) == known.end()) {
      message = "unknown measure '" + name + "'";
      message += did_you_mean(name, known);
    }
    if (!message.empty()) throw InputError("--measures", 0, "", message);
  }
}

template <typename T>
const std::vector<T>& site_array(const VtiImage& image, const fs::path& file,
                                 const std::string& name) {
  const VtiArray* array = image.find(name);
  const auto* values = array != nullptr ? std::get_if<std::vector<T>>(&array->values) : nullptr;
  if (values == nullptr || array->components != 1) {
    throw file_error(file, "no one-component " +
                               std::string(std::is_same_v<T, double> ? "Float64" : "UInt32") +
                               " array '" + name + "'");
  }
  return *values;
}

// What the frames add up to: the contact pairs of each, and the head-to-tail counts.
struct FrameSeries {
  std::vector<mm::ContactFrame> contacts;
  std::int64_t pairs = 0;
  std::int64_t obtuse = 0;
  std::int64_t triangle = 0;

  void add(const CpmState& state, std::int64_t mcs) {
    mm::ContactFrame frame{mcs, mm::contact_pairs(state.lattice())};
    const std::vector<CellShape> shapes = mm::cell_shapes(state.cells());
    for (const mm::ContactPair& p : frame.pairs) {
      obtuse += mm::head_to_tail_obtuse(shapes[p.first], shapes[p.second]) ? 1 : 0;
      triangle += mm::head_to_tail_triangle(shapes[p.first], shapes[p.second]) ? 1 : 0;
    }
    pairs += static_cast<std::int64_t>(frame.pairs.size());
    contacts.push_back(std::move(frame));
  }
};

std::optional<double> number_in(const std::string& text) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

std::size_t required_column(const CsvTable& table, const fs::path& path, const std::string& name) {
  if (auto c = table.column(name)) return *c;
  throw file_error(path, "no column '" + name + "'");
}

double number_at(const std::vector<std::string>& row, std::size_t column, const fs::path& path) {
  if (auto v = number_in(row[column])) return *v;
  throw file_error(path, "'" + row[column] + "' is not a number");
}

// Centroid tracks per cell from cells.csv (already unwrapped across periodic boundaries).
struct CellTracks {
  std::vector<mm::Track> tracks;
  std::vector<CellId> cells;
  double seconds_per_mcs = 0.0;  // from time_s; 0 when empty
};

CellTracks read_tracks(const CsvTable& table, const fs::path& path) {
  const std::size_t mcs = required_column(table, path, "mcs");
  const std::size_t cell = required_column(table, path, "cell");
  const std::size_t x = required_column(table, path, "centroid_x_px");
  const std::size_t y = required_column(table, path, "centroid_y_px");
  const std::optional<std::size_t> time = table.column("time_s");
  std::map<CellId, mm::Track> by_cell;
  CellTracks out;
  for (const std::vector<std::string>& row : table.rows) {
    const auto step = static_cast<std::int64_t>(number_at(row, mcs, path));
    by_cell[static_cast<CellId>(number_at(row, cell, path))].push_back(
        {step, number_at(row, x, path), number_at(row, y, path)});
    if (time && step > 0) {
      if (auto t = number_in(row[*time])) out.seconds_per_mcs = *t / static_cast<double>(step);
    }
  }
  for (auto& [id, track] : by_cell) {
    out.cells.push_back(id);
    out.tracks.push_back(std::move(track));
  }
  return out;
}

std::int64_t sampling_interval(const std::vector<mm::Track>& tracks) {
  std::int64_t interval = 0;
  for (const mm::Track& t : tracks) {
    for (std::size_t i = 1; i < t.size(); ++i) {
      const std::int64_t d = t[i].mcs - t[i - 1].mcs;
      if (d > 0 && (interval == 0 || d < interval)) interval = d;
    }
  }
  return interval;
}

// D (eq. 2.13) over lags from the sampling interval to a quarter of the longest track (later
// lags rest on few time origins), at least three intervals.
json dispersion_json(const CellTracks& tracks, double spacing_um) {
  std::int64_t span = 0;
  for (const mm::Track& t : tracks.tracks) {
    if (!t.empty()) span = std::max(span, t.back().mcs - t.front().mcs);
  }
  mm::DispersionOptions options;
  options.min_lag_mcs = std::max<std::int64_t>(sampling_interval(tracks.tracks), 1);
  options.max_lag_mcs = std::max(3 * options.min_lag_mcs, span / 4);
  json j{{"min_lag_mcs", options.min_lag_mcs},
         {"max_lag_mcs", options.max_lag_mcs},
         {"intercept", "free"},
         {"interval", "across cells (Student t)"}};
  try {
    const mm::DispersionFit fit = mm::fit_dispersion(tracks.tracks, options);
    const double um2 = spacing_um * spacing_um;
    j["d_sites2_per_mcs"] = fit.d;
    j["ci95_sites2_per_mcs"] = {fit.interval.low, fit.interval.high};
    j["d_um2_per_mcs"] = fit.d * um2;
    j["ci95_um2_per_mcs"] = {fit.interval.low * um2, fit.interval.high * um2};
    j["cells"] = fit.cells;
  } catch (const std::invalid_argument& e) {
    j["d_sites2_per_mcs"] = nullptr;
    j["note"] = e.what();
  }
  // Each cell's own time-averaged D over the same lags, and its D from the origin (eq. 2.10):
  // what an ensemble of one-cell runs averages over runs.
  mm::DispersionOptions one = options;
  one.interval = mm::CiMethod::kFitResiduals;
  json per_cell = json::array();
  for (std::size_t i = 0; i < tracks.tracks.size(); ++i) {
    json cell{{"cell", tracks.cells[i]}};
    try {
      cell["d_sites2_per_mcs"] = mm::fit_dispersion(std::span(&tracks.tracks[i], 1), one).d;
    } catch (const std::invalid_argument&) {
      cell["d_sites2_per_mcs"] = nullptr;
    }
    try {
      cell["origin_d_sites2_per_mcs"] = mm::origin_dispersion(tracks.tracks[i]);
    } catch (const std::invalid_argument&) {
      cell["origin_d_sites2_per_mcs"] = nullptr;
    }
    per_cell.push_back(std::move(cell));
  }
  j["per_cell"] = std::move(per_cell);
  return j;
}

json durotaxis_json(const CellTracks& tracks, double spacing_um) {
  if (tracks.seconds_per_mcs <= 0) {
    return {{"mean_fit_um_per_h", nullptr}, {"note", "cells.csv has no time_s (no time scale)"}};
  }
  json per_cell = json::array();
  double fit = 0.0, net_x = 0.0, net_path = 0.0;
  for (std::size_t i = 0; i < tracks.tracks.size(); ++i) {
    if (tracks.tracks[i].size() < 2) continue;
    const mm::DurotaxisSpeed s =
        mm::durotaxis_speed(tracks.tracks[i], spacing_um, tracks.seconds_per_mcs);
    per_cell.push_back({{"cell", tracks.cells[i]},
                        {"fit_um_per_h", s.fit_um_per_h},
                        {"net_x_um_per_h", s.net_x_um_per_h},
                        {"net_path_um_per_h", s.net_path_um_per_h}});
    fit += s.fit_um_per_h;
    net_x += s.net_x_um_per_h;
    net_path += s.net_path_um_per_h;
  }
  if (per_cell.empty()) return {{"mean_fit_um_per_h", nullptr}, {"note", "no track of two points"}};
  const auto n = static_cast<double>(per_cell.size());
  return {{"seconds_per_mcs", tracks.seconds_per_mcs},
          {"mean_fit_um_per_h", fit / n},
          {"mean_net_x_um_per_h", net_x / n},
          {"mean_net_path_um_per_h", net_path / n},
          {"per_cell", per_cell}};
}

json duration_statistics(std::vector<double> durations) {
  if (durations.empty()) return {{"count", 0}, {"mean_mcs", nullptr}, {"median_mcs", nullptr}};
  std::sort(durations.begin(), durations.end());
  const std::size_t n = durations.size();
  double sum = 0.0;
  for (double d : durations) sum += d;
  const double median =
      n % 2 == 1 ? durations[n / 2] : 0.5 * (durations[n / 2 - 1] + durations[n / 2]);
  return {{"count", n}, {"mean_mcs", sum / static_cast<double>(n)}, {"median_mcs", median}};
}

// Contact events need a constant frame interval: the frames from the first on the grid
// first + k·(second − first), up to the first that is off it (typically the last MCS of a run
// whose length is not a multiple of vti_every).
json contacts_json(const std::vector<mm::ContactFrame>& frames) {
  std::vector<mm::ContactFrame> regular;
  for (const mm::ContactFrame& f : frames) {
    const std::int64_t step = regular.size() < 2 ? 0 : regular[1].mcs - regular[0].mcs;
    if (regular.size() >= 2 && f.mcs != regular.back().mcs + step) break;
    regular.push_back(f);
  }
  const std::vector<mm::ContactEvent> events = mm::contact_events(regular);
  std::vector<double> all, complete;
  for (const mm::ContactEvent& e : events) {
    all.push_back(static_cast<double>(e.duration_mcs));
    if (!e.open_at_start && !e.open_at_end) complete.push_back(static_cast<double>(e.duration_mcs));
  }
  return {{"frames_used", regular.size()},
          {"interval_mcs", regular.size() > 1 ? regular[1].mcs - regular[0].mcs : 0},
          {"events", events.size()},
          {"durations", duration_statistics(all)},
          {"complete_durations", duration_statistics(complete)}};
}

json alignment_json(const FrameSeries& series) {
  const auto fraction = [&](std::int64_t aligned) -> json {
    if (series.pairs == 0) return nullptr;
    return static_cast<double>(aligned) / static_cast<double>(series.pairs);
  };
  return {{"contact_pairs", series.pairs},
          {"obtuse_fraction", fraction(series.obtuse)},
          {"triangle_fraction", fraction(series.triangle)}};
}

// Contacts made from metrics.csv's contact_pairs column (fig. 2.4E): the samples at which some
// pair touches after a sample at which none did. Needs no lattice frames.
json metrics_contacts_json(const fs::path& run_dir) {
  const fs::path path = run_dir / "metrics.csv";
  const std::optional<CsvTable> table = read_csv_table(path);
  const std::optional<std::size_t> column = table ? table->column("contact_pairs") : std::nullopt;
  if (!column) return nullptr;
  std::int64_t events = 0;
  bool touching_before = false;
  for (std::size_t i = 0; i < table->rows.size(); ++i) {
    const bool touching = number_at(table->rows[i], *column, path) > 0.0;
    if (i > 0 && touching && !touching_before) ++events;
    touching_before = touching;
  }
  return {
      {"source", "metrics.csv contact_pairs"}, {"samples", table->rows.size()}, {"events", events}};
}

json cumulative_energy_json(const fs::path& run_dir) {
  const fs::path path = run_dir / "metrics.csv";
  const std::optional<CsvTable> table = read_csv_table(path);
  const std::optional<std::size_t> column =
      table ? table->column(std::string(kCumulativeEnergyMetric)) : std::nullopt;
  if (!column || table->rows.empty()) return nullptr;
  const std::size_t mcs = required_column(*table, path, "mcs");
  json steps = json::array(), values = json::array();
  for (const std::vector<std::string>& row : table->rows) {
    steps.push_back(static_cast<std::int64_t>(number_at(row, mcs, path)));
    values.push_back(number_at(row, *column, path));
  }
  return {{"source", "metrics.csv"}, {"final", values.back()}, {"mcs", steps}, {"values", values}};
}

// Reads every frame into `simulation`, writes the measures of each through `table` and
// returns their contacts and alignment counts.
FrameSeries analyse_frames(const std::vector<LatticeFrame>& frames, Simulation& simulation,
                           double spacing_um, MetricsObserver& table) {
  FrameSeries series;
  for (const LatticeFrame& frame : frames) {
    load_frame(read_vti(frame.path), frame.path, simulation, spacing_um);
    table.observe({simulation.state(), simulation.hamiltonian(), frame.mcs});
    series.add(simulation.state(), frame.mcs);
  }
  return series;
}

}  // namespace

// lattice/mcs_NNNNNN.vti, by MCS; other names (temporary files) are ignored.
std::vector<LatticeFrame> lattice_frames(const fs::path& run_dir) {
  const fs::path dir = run_dir / "lattice";
  std::vector<LatticeFrame> frames;
  if (fs::is_directory(dir)) {
    for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      if (name.size() <= 8 || name.rfind("mcs_", 0) != 0 || entry.path().extension() != ".vti") {
        continue;
      }
      std::int64_t mcs = 0;
      const char* first = name.data() + 4;
      const char* last = name.data() + name.size() - 4;
      const auto [end, error] = std::from_chars(first, last, mcs);
      if (error == std::errc() && end == last) frames.push_back({mcs, entry.path()});
    }
  }
  if (frames.empty()) {
    throw file_error(dir,
                     "no lattice frames (mcs_NNNNNN.vti): run the scenario with "
                     "output.vti_every > 0 to save them");
  }
  std::sort(frames.begin(), frames.end(),
            [](const LatticeFrame& a, const LatticeFrame& b) { return a.mcs < b.mcs; });
  return frames;
}

// The frame's cell ids into the simulation's state, its adhesion sizes (if any) into the
// adhesion_size field; the frame must come from this scenario (size, spacing, cells, kinds).
void load_frame(const VtiImage& image, const fs::path& file, Simulation& simulation,
                double spacing_um) {
  CpmState& state = simulation.state();
  const Lattice& lattice = state.lattice();
  if (image.width != lattice.width() || image.height != lattice.height() ||
      image.spacing_um != spacing_um) {
    throw file_error(file, fmt::format("a {}×{} lattice at {} µm, the scenario has {}×{} at {} µm",
                                       image.width, image.height, image.spacing_um, lattice.width(),
                                       lattice.height(), spacing_um));
  }
  const std::vector<std::uint32_t>& ids = site_array<std::uint32_t>(image, file, "cell_id");
  const CellId cells = state.cells().cell_count();
  for (int y = 0; y < lattice.height(); ++y) {
    for (int x = 0; x < lattice.width(); ++x) {
      const CellId id = ids[static_cast<std::size_t>(x + y * lattice.width())];
      if (id >= cells) {
        throw file_error(file, fmt::format("cell id {} at site ({}, {}): the scenario has cells "
                                           "1..{}",
                                           id, x, y, cells - 1));
      }
      state.copy_site(lattice.index(x, y), id);
    }
  }
  state.recount();
  if (image.find("kind") != nullptr) {
    const std::vector<std::uint32_t>& kinds = site_array<std::uint32_t>(image, file, "kind");
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (kinds[i] != state.cells().kind(ids[i])) {
        throw file_error(file, fmt::format("cell {} has kind {} here, {} in the scenario", ids[i],
                                           kinds[i], state.cells().kind(ids[i])));
      }
    }
  }
  if (image.find("adhesion_size") != nullptr && simulation.fields().has("adhesion_size")) {
    const std::vector<double>& size = site_array<double>(image, file, "adhesion_size");
    SiteField<double>& field = simulation.fields().get<double>("adhesion_size");
    for (int y = 0; y < lattice.height(); ++y)
      for (int x = 0; x < lattice.width(); ++x)
        field.at(x, y) = size[static_cast<std::size_t>(x + y * lattice.width())];
  }
}

json track_measures(const fs::path& run_dir, double spacing_um) {
  const fs::path path = run_dir / "cells.csv";
  const std::optional<CsvTable> table = read_csv_table(path);
  if (!table) return {{"note", "no cells.csv"}};
  const CellTracks tracks = read_tracks(*table, path);
  return {{"dispersion", dispersion_json(tracks, spacing_um)},
          {"durotaxis", durotaxis_json(tracks, spacing_um)}};
}

RunAnalysis analyse_run(const fs::path& run_dir, const RunAnalysisOptions& options) {
  const fs::path scenario_file = run_dir / "scenario.toml";
  if (!fs::is_regular_file(scenario_file)) {
    throw file_error(run_dir, "not a run folder (no scenario.toml)");
  }
  if (is_nodal_scenario_file(scenario_file.string())) {
    throw file_error(scenario_file, "a Nodal/FurinA run has no lattice to analyse");
  }
  const Scenario scenario = load_scenario(scenario_file.string());
  check_analysis_measures(options.measures);
  const std::vector<LatticeFrame> frames = lattice_frames(run_dir);
  Simulation simulation = build_simulation(scenario);
  // The metrics.csv columns (less H_cum), or --measures.
  MetricsSettings settings = metrics_settings(simulation, scenario);
  if (options.measures.empty()) {
    std::erase(settings.measures, std::string(kCumulativeEnergyMetric));
  } else {
    settings.measures = options.measures;
  }
  const double spacing_um = scenario.lattice().real("spacing");
  RunAnalysis result;
  result.csv = options.csv.empty() ? run_dir / "analysis.csv" : options.csv;
  result.json = fs::path(result.csv).replace_extension(".json");
  result.frames = frames.size();
  MetricsObserver table(result.csv, settings, &simulation.fields());
  try {
    const FrameSeries series = analyse_frames(frames, simulation, spacing_um, table);
    result.summary = json{{"run_dir", run_dir.string()},
                          {"frames", frames.size()},
                          {"first_mcs", frames.front().mcs},
                          {"last_mcs", frames.back().mcs},
                          {"measures", settings.measures},
                          {"tracks", track_measures(run_dir, spacing_um)},
                          {"contacts", contacts_json(series.contacts)},
                          {"metrics_contacts", metrics_contacts_json(run_dir)},
                          {"head_to_tail", alignment_json(series)},
                          {"H_cum", cumulative_energy_json(run_dir)}};
    write_file_atomically(result.json, result.summary.dump(2) + "\n");
    table.finish();
  } catch (...) {
    // No half-written analysis.csv.partial is left behind a failed analysis.
    std::error_code ignored;
    fs::remove(fs::path(result.csv) += ".partial", ignored);
    throw;
  }
  return result;
}

namespace {

// The run's spacing in µm: summary.json's lattice.spacing_um (every finished run folder has it).
double run_spacing_um(const fs::path& run_dir) {
  const fs::path path = run_dir / "summary.json";
  std::ifstream in(path);
  if (!in) throw file_error(run_dir, "not a finished run folder (no summary.json)");
  try {
    return json::parse(in).at("lattice").at("spacing_um").get<double>();
  } catch (const json::exception& e) {
    throw file_error(path, std::string("no lattice.spacing_um: ") + e.what());
  }
}

}  // namespace

RunAnalysis analyse_tracks(const fs::path& run_dir, const fs::path& json_path) {
  const double spacing_um = run_spacing_um(run_dir);
  RunAnalysis result;
  result.json = json_path.empty() ? run_dir / "analysis.json" : json_path;
  result.summary = json{{"run_dir", run_dir.string()},
                        {"kind", "tracks"},
                        {"spacing_um", spacing_um},
                        {"tracks", track_measures(run_dir, spacing_um)},
                        {"metrics_contacts", metrics_contacts_json(run_dir)},
                        {"H_cum", cumulative_energy_json(run_dir)}};
  write_file_atomically(result.json, result.summary.dump(2) + "\n");
  return result;
}

}  // namespace cellmatrix
