// `cellmatrix analyze RUN_DIR [--measures a,b,...] [--out FILE]`: the measures of a finished
// run from its saved lattices, without running it again (scenario/run_analysis.hpp).
// `--tracks-only [--out FILE.json]`: only what cells.csv and metrics.csv give (no frames).
#include <cstdio>
#include <exception>

#include "cellmatrix/core/error.hpp"
#include "cellmatrix/scenario/run_analysis.hpp"
#include "commands.hpp"

namespace cellmatrix::cli {

int analyze_command(const AnalyzeOptions& options) {
  try {
    if (options.tracks_only) {
      if (!options.measures.empty()) {
        throw InputError("--measures", 0, "", "--tracks-only reads no frames: no --measures");
      }
      const RunAnalysis result = analyse_tracks(options.run_dir, options.out);
      std::printf("analysis: %s (tracks only)\n", result.json.string().c_str());
      return 0;
    }
    RunAnalysisOptions analysis;
    analysis.measures = options.measures;
    analysis.csv = options.out;
    const RunAnalysis result = analyse_run(options.run_dir, analysis);
    std::printf("analysis: %s, %s (%zu frames)\n", result.csv.string().c_str(),
                result.json.string().c_str(), result.frames);
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.located_message().c_str());
    return 2;
  } catch (const VtiReadError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace cellmatrix::cli
