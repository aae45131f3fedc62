// `cellmatrix report DIR`: one self-contained HTML page (no network: frames and the movie as
// data URIs, plots as inline SVG from io/svg_plot) that shows what a run did.
//   - a run folder → RUN_DIR/report.html: summary, first/middle/last frames and the movie,
//     time series of every cells.csv shape measure (mean ± SD over the cells, speed from the
//     centroid steps) and of every metrics.csv column, the resolved parameters with their
//     units and documentation (which cite the thesis equations), the phase times, the solver
//     and sampler statistics, the provenance;
//   - a sweep folder → SWEEP_DIR/report.html: every summary.csv measure against the varied
//     key, mean ± SD over the replicates with n stated, one panel per measure.
// A small script at the end of the page records whether every image decoded
// (body[data-images]), which the Chromium test reads back.
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cellmatrix/io/atomic_file.hpp"
#include "cellmatrix/io/base64.hpp"
#include "cellmatrix/io/csv_reader.hpp"
#include "cellmatrix/io/mcs_files.hpp"
#include "cellmatrix/io/svg_plot.hpp"
#include "cellmatrix/morphometry/measures.hpp"
#include "cellmatrix/scenario/expected_section.hpp"
#include "cellmatrix/scenario/section_registry.hpp"
#include "commands.hpp"

namespace cellmatrix::cli {
namespace {

namespace fs = std::filesystem;

// A movie larger than this is linked, not embedded (the page would be unwieldy).
constexpr std::uintmax_t kMaxEmbeddedMovie = 40u << 20;

const char kStyle[] = R"(<style>
body { font-family: sans-serif; margin: 24px auto; max-width: 1320px; color: #222; }
h1 { font-size: 22px; } h2 { font-size: 17px; border-bottom: 1px solid #ccc; padding-bottom: 3px; }
table { border-collapse: collapse; font-size: 13px; margin: 6px 0 14px; }
td, th { border: 1px solid #ddd; padding: 3px 7px; text-align: left; vertical-align: top; }
th { background: #f3f3f3; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
.grid { display: flex; flex-wrap: wrap; gap: 10px; }
figure { margin: 0; } figcaption { font-size: 12px; color: #555; text-align: center; max-width: 420px; }
figcaption .expected { color: #1d6e29; }
img.frame, video { width: 400px; height: auto; border: 1px solid #ccc; image-rendering: pixelated; }
.bar { background: #0072B2; height: 11px; display: inline-block; }
.note { color: #666; font-size: 13px; }
</style>)";

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CommandError(1, "cannot read " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string data_uri(const fs::path& path, const char* mime) {
  const std::string bytes = read_bytes(path);
  std::string out = std::string("data:") + mime + ";base64,";
  Base64Encoder<std::string> encoder(out);
  for (const char c : bytes) encoder.add(static_cast<std::uint8_t>(c));
  encoder.finish();
  return out;
}

std::string number_text(double v, const char* format = "%.4g") {
  if (!std::isfinite(v)) return "–";
  char text[48];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

std::optional<double> parse_number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return std::nullopt;
  return v;
}

// A TOML value as the scenario file would spell it (strings without quotes).
std::string toml_text(const toml::node& node) {
  if (const auto* s = node.as_string()) return s->get();
  if (const auto* f = node.as_floating_point()) return number_text(f->get(), "%.15g");
  std::ostringstream text;
  if (const auto* a = node.as_array()) {
    text << *a;
  } else if (const auto* t = node.as_table()) {
    text << toml::toml_formatter(*t, toml::format_flags::none);
  } else {
    node.visit([&](const auto& value) { text << value; });
  }
  std::string out = text.str();
  std::replace(out.begin(), out.end(), '\n', ' ');
  return out;
}

// ---- the run's tables ----------------------------------------------------------------------

// Mean and SD of a column's finite values.
struct Moments {
  double mean = NAN;
  double sd = NAN;
  int n = 0;
};

Moments moments(const std::vector<double>& values) {
  Moments m;
  double sum = 0, squares = 0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    sum += v;
    squares += v * v;
    ++m.n;
  }
  if (m.n == 0) return m;
  m.mean = sum / m.n;
  m.sd = m.n > 1 ? std::sqrt(std::max(0.0, (squares - sum * m.mean) / (m.n - 1))) : 0.0;
  return m;
}

double cell_value(const CsvTable& table, const std::vector<std::string>& row, const char* name) {
  const auto column = table.column(name);
  if (!column) return NAN;
  return parse_number(row[*column]).value_or(NAN);
}

// The [[expected]] ranges of the run's scenario.toml (scenario/expected_section.hpp), by
// measure name ("cells.area", "metrics.compactness"): the band (labelled with its range) and
// its source, which goes under the plot.
struct Expected {
  PlotBand band;
  std::string source;
};
using ExpectedBands = std::map<std::string, std::vector<Expected>>;

ExpectedBands expected_bands(const toml::table& scenario) {
  ExpectedBands bands;
  const toml::array* entries = scenario["expected"].as_array();
  if (entries == nullptr) return bands;
  for (const toml::node& node : *entries) {
    const toml::table* t = node.as_table();
    if (t == nullptr) continue;
    const double low = (*t)["low"].value_or(NAN), high = (*t)["high"].value_or(NAN);
    const std::string source = (*t)["source"].value_or(std::string());
    const auto from = (*t)["from_mcs"].value_or(std::int64_t{0});
    std::string label = "thesis: " + number_text(low) + "–" + number_text(high);
    if (from > 0) label += " from MCS " + std::to_string(from);
    bands[(*t)["measure"].value_or(std::string())].push_back(
        {{low, high, static_cast<double>(from), label}, source});
  }
  return bands;
}

// A figure: the plot of `spec` with the measure's bands, and a caption of `caption` and each
// band's source.
std::string figure_with_bands(PlotSpec spec, const std::vector<PlotSeries>& series,
                              const ExpectedBands& bands, const std::string& measure,
                              const std::string& caption) {
  std::string sources;
  if (const auto found = bands.find(measure); found != bands.end()) {
    for (const Expected& e : found->second) {
      spec.bands.push_back(e.band);
      sources += "<br><span class=\"expected\">shaded, " + html_escape(e.band.label) + ": " +
                 html_escape(e.source) + "</span>";
    }
  }
  return "<figure>" + svg_plot(spec, series) + "<figcaption>" + html_escape(caption) + sources +
         "</figcaption></figure>";
}

// The per-cell series of cells.csv per sample (expected_section.hpp's list): mean ± SD over
// the cells, lengths in µm, with the scenario's expected ranges.
std::string cell_series_plots(const CsvTable& cells, double spacing_um,
                              const ExpectedBands& bands) {
  const auto& measures = cell_series_measures();
  std::map<double, std::map<std::string, std::vector<double>>> by_mcs;
  std::map<std::string, std::pair<double, std::pair<double, double>>> last_position;
  for (const auto& row : cells.rows) {
    const double mcs = cell_value(cells, row, "mcs");
    for (const CellSeriesMeasure& m : measures) {
      if (*m.column == '\0') continue;
      by_mcs[mcs][m.measure].push_back(cell_value(cells, row, m.column) *
                                       std::pow(spacing_um, m.spacing_power));
    }
    by_mcs[mcs]["cells.count"].push_back(1.0);
    // Speed from the centroid step since the cell's previous sample.
    const std::string id = row[*cells.column("cell")];
    const double x = cell_value(cells, row, "centroid_x_px");
    const double y = cell_value(cells, row, "centroid_y_px");
    if (const auto found = last_position.find(id); found != last_position.end()) {
      const auto& [at, where] = found->second;
      if (mcs > at) {
        const double step = std::hypot(x - where.first, y - where.second) * spacing_um;
        by_mcs[mcs]["cells.speed"].push_back(step / (mcs - at));
      }
    }
    last_position[id] = {mcs, {x, y}};
  }
  std::string out;
  for (const CellSeriesMeasure& m : measures) {
    const bool count = std::string_view(m.measure) == "cells.count";
    PlotSeries s{m.title, {}, {}, {}, false};
    for (const auto& [mcs, values] : by_mcs) {
      const auto found = values.find(m.measure);
      const Moments moment = found == values.end() ? Moments{} : moments(found->second);
      s.x.push_back(mcs);
      s.y.push_back(count ? moment.n : moment.mean);
      s.spread.push_back(count ? 0.0 : moment.sd);
    }
    out += figure_with_bands({std::string(m.title) + " (mean ± SD over the cells)", "MCS", m.unit},
                             {s}, bands, m.measure, m.measure);
  }
  return out;
}

// A metrics.csv column's unit and definition from the measure registry ("" if it has none).
std::pair<std::string, std::string> measure_unit_and_definition(const std::string& name) {
  for (const morphometry::ScalarMeasure& m : morphometry::scalar_measures()) {
    if (m.name == name) return {std::string(m.unit), std::string(m.definition)};
  }
  return {"", ""};
}

// Every metrics.csv column against MCS, labelled with its unit and captioned with its
// definition.
std::string metrics_plots(const CsvTable& metrics, const ExpectedBands& bands) {
  std::string out;
  const auto mcs_column = metrics.column("mcs");
  if (!mcs_column) return out;
  for (std::size_t c = 0; c < metrics.header.size(); ++c) {
    const std::string& name = metrics.header[c];
    if (name == "mcs" || name == "time_s") continue;
    PlotSeries s{name, {}, {}, {}, false};
    for (const auto& row : metrics.rows) {
      s.x.push_back(parse_number(row[*mcs_column]).value_or(NAN));
      s.y.push_back(parse_number(row[c]).value_or(NAN));
    }
    const auto [unit, definition] = measure_unit_and_definition(name);
    out += figure_with_bands({name, "MCS", unit.empty() ? name : unit}, {s}, bands,
                             "metrics." + name, definition);
  }
  return out;
}

// ---- parameters ----------------------------------------------------------------------------

const ParamSpec* find_param(const SectionEntry& section, const toml::table& table,
                            const std::string& table_name, const std::string& key) {
  std::string type;
  if (section.typing != SectionTyping::kUntyped) {
    type = table["type"].value_or(section.typing == SectionTyping::kTypeDefaultsName ? table_name
                                                                                     : "");
  }
  for (const ObjectSpec* spec : section.specs()) {
    if (section.typing != SectionTyping::kUntyped && spec->type != type) continue;
    for (const ParamSpec& p : spec->params) {
      if (p.key == key) return &p;
    }
  }
  return nullptr;
}

void parameter_rows(const SectionEntry* section, const std::string& heading,
                    const toml::table& table, const std::string& table_name, std::string& out) {
  for (const auto& [key, node] : table) {
    const std::string k(key.str());
    const ParamSpec* p = section ? find_param(*section, table, table_name, k) : nullptr;
    out += "<tr><td>" + html_escape(heading) + "</td><td>" + html_escape(k) + "</td><td>" +
           html_escape(toml_text(node)) + "</td><td>" + html_escape(p ? p->unit : "") +
           "</td><td>" + html_escape(p ? p->doc : "") + "</td></tr>";
  }
}

std::string parameter_table(const toml::table& scenario) {
  std::string out =
      "<table><tr><th>section</th><th>key</th><th>value</th><th>unit</th><th>meaning "
      "(thesis equation)</th></tr>";
  for (const auto& [name, node] : scenario) {
    const std::string section_name(name.str());
    if (section_name == "provenance") continue;
    const SectionEntry* section = find_section(section_name);
    if (const auto* array = node.as_array()) {
      for (std::size_t i = 0; i < array->size(); ++i) {
        if (const auto* t = array->get(i)->as_table()) {
          parameter_rows(section, section_name + "[" + std::to_string(i) + "]", *t, "", out);
        }
      }
      continue;
    }
    const auto* table = node.as_table();
    if (!table) continue;
    if (section && section->shape == SectionShape::kNamedTables) {
      for (const auto& [sub, sub_node] : *table) {
        if (const auto* t = sub_node.as_table()) {
          parameter_rows(section, section_name + "." + std::string(sub.str()), *t,
                         std::string(sub.str()), out);
        }
      }
      continue;
    }
    parameter_rows(section, section_name, *table, "", out);
  }
  return out + "</table>";
}

// ---- summary.json --------------------------------------------------------------------------

std::string phase_table(const nlohmann::json& summary) {
  if (!summary.contains("time_per_phase")) return "";
  double total = 0;
  for (const auto& p : summary["time_per_phase"]) total += p.value("seconds", 0.0);
  std::string out = "<table><tr><th>phase</th><th>seconds</th><th>share</th></tr>";
  for (const auto& p : summary["time_per_phase"]) {
    const double s = p.value("seconds", 0.0);
    const double share = total > 0 ? 100.0 * s / total : 0.0;
    out += "<tr><td>" + html_escape(p.value("name", "")) + "</td><td class=\"num\">" +
           number_text(s, "%.3f") +
           "</td><td><span class=\"bar\" style=\"width:" + number_text(2.0 * share, "%.0f") +
           "px\"></span> " + number_text(share, "%.1f") + " %</td></tr>";
  }
  return out + "</table>";
}

std::string json_text(const nlohmann::json& value) {
  return value.is_string() ? value.get<std::string>() : value.dump();
}

// The scalar entries of a JSON object as a two-column table.
std::string scalar_table(const nlohmann::json& object) {
  std::string out = "<table>";
  for (const auto& [key, value] : object.items()) {
    if (value.is_structured()) continue;
    out += "<tr><th>" + html_escape(key) + "</th><td class=\"num\">" +
           html_escape(json_text(value)) + "</td></tr>";
  }
  return out + "</table>";
}

std::string provenance_table(const toml::table& scenario) {
  const auto* provenance = scenario["provenance"].as_table();
  if (!provenance) return "<p class=\"note\">no [provenance] in scenario.toml</p>";
  std::string out = "<table>";
  for (const auto& [key, node] : *provenance) {
    out += "<tr><th>" + html_escape(std::string(key.str())) + "</th><td>" +
           html_escape(toml_text(node)) + "</td></tr>";
  }
  return out + "</table>";
}

// ---- frames and movie ----------------------------------------------------------------------

std::string frames_section(const fs::path& run) {
  const auto frames = files_by_mcs(run / "frames", "png");
  std::string out = "<h2>Frames</h2>";
  if (frames.empty()) {
    return out + "<p class=\"note\">no frames (run with output.frame_every &gt; 0)</p>";
  }
  std::vector<std::pair<long long, fs::path>> ordered(frames.begin(), frames.end());
  std::set<std::size_t> chosen = {0, ordered.size() / 2, ordered.size() - 1};
  out += "<div class=\"grid\">";
  for (std::size_t i : chosen) {
    out += "<figure><img class=\"frame\" alt=\"frame at MCS " + std::to_string(ordered[i].first) +
           "\" src=\"" + data_uri(ordered[i].second, "image/png") + "\"><figcaption>MCS " +
           std::to_string(ordered[i].first) + "</figcaption></figure>";
  }
  const fs::path movie = run / "movie.mp4";
  if (fs::exists(movie) && fs::file_size(movie) <= kMaxEmbeddedMovie) {
    out += "<figure><video controls loop muted src=\"" + data_uri(movie, "video/mp4") +
           "\"></video><figcaption>movie.mp4 (" + std::to_string(frames.size()) +
           " frames)</figcaption></figure>";
  } else {
    out += "<p class=\"note\">" +
           std::string(fs::exists(movie) ? "movie.mp4 is too large to embed; open it beside "
                                           "this page"
                                         : "no movie: make one with <code>cellmatrix movie "
                                           "RUN_DIR</code> and report again") +
           "</p>";
  }
  return out + "</div>";
}

// ---- the pages -----------------------------------------------------------------------------

// Records in body[data-images] whether every image decoded ("ok:N" or "broken:N").
const char kImageCheck[] = R"(<script>
window.addEventListener('load', function () {
  var images = Array.from(document.images);
  var broken = images.filter(function (i) { return !i.complete || i.naturalWidth === 0; });
  document.body.dataset.images = (broken.length ? 'broken:' + broken.length : 'ok:' + images.length);
});
</script>)";

std::string page(const std::string& title, const std::string& body) {
  return "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>" +
         html_escape(title) + "</title>" + kStyle + "</head><body><h1>" + html_escape(title) +
         "</h1>" + body + kImageCheck + "</body></html>\n";
}

std::string run_report(const fs::path& run) {
  const toml::table scenario = toml::parse_file((run / "scenario.toml").string());
  nlohmann::json summary = nlohmann::json::object();
  if (fs::exists(run / "summary.json"))
    summary = nlohmann::json::parse(read_bytes(run / "summary.json"));
  const double spacing = scenario["lattice"]["spacing"].value_or(1.0);
  const ExpectedBands bands = expected_bands(scenario);
  std::string body = "<p>" + html_escape(run.string()) + ": scenario " +
                     html_escape(summary.value("scenario_file", std::string("?"))) + ", " +
                     std::to_string(summary.value("mcs", 0)) + " MCS, seed " +
                     html_escape(json_text(summary.value("seed", nlohmann::json(0)))) +
                     ", lattice spacing " + number_text(spacing) + " µm, wall time " +
                     number_text(summary.value("wall_time_s", NAN), "%.1f") + " s.</p>";
  if (!summary.contains("mcs")) {
    body += "<p class=\"note\">no summary.json: the run has not finished</p>";
  }
  body += frames_section(run);
  body += "<h2>Cells over time (cells.csv)</h2>";
  if (const auto cells = read_csv_table(run / "cells.csv"); cells && !cells->rows.empty()) {
    body += "<div class=\"grid\">" + cell_series_plots(*cells, spacing, bands) + "</div>";
  } else {
    body += "<p class=\"note\">no cells.csv (output.cells_every = 0)</p>";
  }
  body += "<h2>Measures over time (metrics.csv)</h2>";
  if (const auto metrics = read_csv_table(run / "metrics.csv"); metrics && !metrics->rows.empty()) {
    body += "<div class=\"grid\">" + metrics_plots(*metrics, bands) + "</div>";
  } else {
    body +=
        "<p class=\"note\">no metrics.csv (turn it on with output.metrics_every &gt; 0; "
        "<code>cellmatrix describe measures</code> lists the measures)</p>";
  }
  body += "<h2>Parameters (the resolved scenario.toml)</h2>" + parameter_table(scenario);
  body += "<h2>Where the time went</h2>" + phase_table(summary);
  body += "<h2>Sampler and energies</h2>" + scalar_table(summary);
  if (summary.contains("final_energy")) body += scalar_table(summary["final_energy"]);
  if (summary.contains("substrate")) {
    body += "<h2>Substrate solver</h2>" + scalar_table(summary["substrate"]);
  }
  body += "<h2>Provenance</h2>" + provenance_table(scenario);
  return page("cellmatrix run report: " + run.filename().string(), body);
}

// ---- sweep report --------------------------------------------------------------------------

std::string sweep_report(const fs::path& sweep) {
  const nlohmann::json plan = nlohmann::json::parse(read_bytes(sweep / "sweep.json"));
  const auto summary = read_csv_table(sweep / "summary.csv");
  if (!summary || summary->rows.empty()) {
    throw CommandError(2, sweep.string() + ": no finished run in summary.csv to report on");
  }
  std::vector<std::string> keys;
  for (const auto& v : plan["vary"]) keys.push_back(v["key"].get<std::string>());
  const std::set<std::string> not_measures = {"run", "replicate", "seed", "mcs",
                                              "last_sampled_mcs"};
  const std::string x_key = keys.empty() ? "replicate" : keys.front();
  const auto x_column = summary->column(x_key);
  bool numeric_x = x_column.has_value();
  double low = INFINITY, high = -INFINITY;
  for (const auto& row : summary->rows) {
    const auto v = x_column ? parse_number(row[*x_column]) : std::nullopt;
    numeric_x &= v.has_value();
    if (v) low = std::min(low, *v), high = std::max(high, *v);
  }
  const bool log_x = numeric_x && low > 0 && high / low >= 100;
  std::string body = "<p>" + html_escape(sweep.string()) + ": " +
                     std::to_string(summary->rows.size()) + " finished runs of " +
                     std::to_string(plan.value("runs", 0)) + " (" +
                     std::to_string(plan.value("replicates", 0)) + " replicates per value, " +
                     std::to_string(plan.value("mcs", 0)) + " MCS), scenario " +
                     html_escape(plan.value("scenario_file", std::string("?"))) +
                     ". Points: mean ± SD over the replicates; n is given per point.</p>";
  body += "<div class=\"grid\">";
  for (std::size_t c = 0; c < summary->header.size(); ++c) {
    const std::string& measure = summary->header[c];
    if (not_measures.count(measure) || std::count(keys.begin(), keys.end(), measure)) continue;
    // One series per combination of the other varied keys.
    std::map<std::string, std::map<std::string, std::vector<double>>> groups;
    for (const auto& row : summary->rows) {
      std::string others;
      for (std::size_t k = 1; k < keys.size(); ++k) {
        others += (others.empty() ? "" : ", ") + keys[k] + "=" + row[*summary->column(keys[k])];
      }
      groups[others][x_column ? row[*x_column] : "all"].push_back(
          parse_number(row[c]).value_or(NAN));
    }
    std::vector<PlotSeries> series;
    std::string counts;
    for (const auto& [label, by_x] : groups) {
      PlotSeries s{label.empty() ? measure : label, {}, {}, {}, true};
      double index = 0;
      for (const auto& [x, values] : by_x) {
        const Moments m = moments(values);
        s.x.push_back(numeric_x ? parse_number(x).value_or(NAN) : index++);
        s.y.push_back(m.mean);
        s.spread.push_back(m.sd);
        counts += (counts.empty() ? "" : ", ") + x + ": n=" + std::to_string(m.n);
      }
      series.push_back(std::move(s));
    }
    body += "<figure>" + svg_plot({measure, x_key, measure, log_x}, series) + "<figcaption>" +
            html_escape(counts) + "</figcaption></figure>";
  }
  body += "</div>";
  return page("cellmatrix sweep report: " + sweep.filename().string(), body);
}

void make_report(const ReportOptions& options) {
  const fs::path dir = options.dir;
  const bool sweep = fs::exists(dir / "sweep.json") && fs::exists(dir / "runs.csv");
  if (!sweep && !fs::exists(dir / "scenario.toml")) {
    throw CommandError(2, dir.string() +
                              ": neither a run folder (scenario.toml) nor a sweep "
                              "folder (sweep.json, runs.csv)");
  }
  const fs::path out = options.out.empty() ? dir / "report.html" : fs::path(options.out);
  write_file_atomically(out, sweep ? sweep_report(dir) : run_report(dir));
  std::printf("%s\n", out.string().c_str());
}

}  // namespace

int report_command(const ReportOptions& options) {
  try {
    make_report(options);
    return 0;
  } catch (const CommandError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return e.status;
  } catch (const toml::parse_error& e) {
    std::fprintf(stderr, "error: %s: %s\n", options.dir.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

}  // namespace cellmatrix::cli
