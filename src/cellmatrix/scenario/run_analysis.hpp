// What `cellmatrix analyze RUN_DIR` computes, as a library: the measures of a finished run from
// its saved lattices, without running it again (the Python API and the figure scripts use the
// same code).
//
// The scenario is rebuilt from RUN_DIR/scenario.toml (build_simulation: the same lattice,
// kinds and cells), and every lattice/mcs_NNNNNN.vti is loaded into its CpmState through the
// one mutator (copy_site per changed site), then the registry is recounted from the lattice.
// The frame's scalar measures go to analysis.csv through the observer that writes metrics.csv
// live, so the two tables have the same columns and, for frames of the same MCS, the same
// numbers. analysis.json holds what needs the whole series: D from the cells.csv centroid
// tracks, contact events and durations, head-to-tail fractions over all frames, durotaxis
// speed, and H_cum from metrics.csv (a sampler ledger that no lattice holds).
//
// On a periodic axis a recount puts each cell's moments on the image of its first site in
// raster order, whereas a live run keeps them continuous: a cell straddling the seam may then
// have its centroid one period away from the live one, which moves the measures that use
// centroids (order parameter, head-to-tail); on walled lattices the recount is exact.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cellmatrix/coupling/simulation.hpp"
#include "cellmatrix/io/vti_reader.hpp"

namespace cellmatrix {

struct LatticeFrame {
  std::int64_t mcs = 0;
  std::filesystem::path path;
};

// RUN_DIR/lattice/mcs_NNNNNN.vti, by MCS; other names (temporary files) are ignored. An
// InputError naming the folder when there is none.
std::vector<LatticeFrame> lattice_frames(const std::filesystem::path& run_dir);

// The frame's cell ids into the simulation's state, its adhesion sizes (if any) into the
// adhesion_size field; the frame must come from this scenario (size, spacing, cells, kinds).
void load_frame(const VtiImage& image, const std::filesystem::path& file, Simulation& simulation,
                double spacing_um);

// The cells.csv track measures of a run folder: D (eq. 2.13) with its interval, and the
// durotaxis speeds ({"note": "no cells.csv"} without the table); per cell, its own D over the
// same lags and its D from the origin (eq. 2.10).
nlohmann::json track_measures(const std::filesystem::path& run_dir, double spacing_um);

struct RunAnalysisOptions {
  std::vector<std::string> measures;  // empty: the scenario's output.metrics, without H_cum
  std::filesystem::path csv;          // analysis.csv ("" = RUN_DIR/analysis.csv); the JSON
                                      // goes beside it with the extension .json
};

struct RunAnalysis {
  std::filesystem::path csv;
  std::filesystem::path json;
  std::size_t frames = 0;
  nlohmann::json summary;  // what analysis.json holds
};

// The measures that need no lattice frames and no rebuilt scenario, from cells.csv, metrics.csv
// and summary.json alone: the track measures (D pooled and per cell, D from the origin
// eq. 2.10, durotaxis speed), contacts made from metrics.csv's contact_pairs, H_cum. Written
// to `json_path` (RUN_DIR/analysis.json if empty) with "kind": "tracks"; the figure scripts
// read it instead of computing these in Python. InputError for a folder without summary.json.
RunAnalysis analyse_tracks(const std::filesystem::path& run_dir,
                           const std::filesystem::path& json_path = {});

// Writes analysis.csv and analysis.json (atomically; nothing half-written on failure) and
// returns what it wrote. InputError (or VtiReadError) for a folder that is no run folder of a
// lattice scenario, a frame that does not fit the scenario, or a bad measure name.
RunAnalysis analyse_run(const std::filesystem::path& run_dir,
                        const RunAnalysisOptions& options = {});

}  // namespace cellmatrix
