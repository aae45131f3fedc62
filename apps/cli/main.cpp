// cellmatrix — command-line interface: run | sweep | analyze | movie | report | validate |
// describe.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "cellmatrix/core/build_info.hpp"
#include "cellmatrix/core/memory_budget.hpp"
#include "cellmatrix/core/validate.hpp"
#include "commands.hpp"
#include "sweep_command.hpp"

namespace {

// `cellmatrix rnu`: CLI11 would say only "A subcommand is required"; name the closest command.
bool is_unknown_command(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return false;
  const std::string word = argv[1];
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  for (const std::string& name : names) {
    if (name == word) return false;
  }
  std::fprintf(stderr, "error: unknown command '%s'%s\n", word.c_str(),
               cellmatrix::did_you_mean(word, names, " (see --help)").c_str());
  return true;
}

// --max-memory SIZE (run, sweep, validate): the memory budget a run's lattice, substrate,
// fields and frames are checked against (core/memory_budget.hpp).
void add_max_memory_option(CLI::App& command, std::string& max_memory) {
  command
      .add_option("--max-memory", max_memory,
                  "memory a run may use, e.g. 8G or 512M (default: the available memory)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            return cellmatrix::parse_bytes(text) ? std::string()
                                                 : "must be a size such as 8G, 512M or "
                                                   "1000000 (bytes), not '" +
                                                       text + "'";
          },
          "SIZE", "size"));
}

int dispatch(int argc, char** argv);

}  // namespace

// Every exception ends as one line and exit 1 (bad input is exit 2, reported by the commands):
// std::bad_alloc used to abort with SIGABRT.
int main(int argc, char** argv) {
  try {
    return dispatch(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "error: out of memory (a lattice, solver or frame larger than the machine's "
                 "memory; --max-memory sets the budget that is checked first)\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "error: unknown failure\n");
  }
  return 1;
}

namespace {

int dispatch(int argc, char** argv) {
  CLI::App app{"cellmatrix: cell–ECM mechanics with the Cellular Potts Model"};
  app.require_subcommand(1);
  app.set_version_flag("--version", CELLMATRIX_VERSION " (" CELLMATRIX_GIT_HASH ")");

  std::string max_memory;
  cellmatrix::cli::RunOptions run;
  std::uint64_t seed = 0;
  std::int64_t mcs = 0;
  CLI::App* run_app = app.add_subcommand("run", "run a scenario (default: the built-in one)");
  run_app->add_option("scenario", run.scenario, "scenario TOML file");
  run_app->add_option("--set", run.overrides, "override a scenario key: KEY=VALUE")
      ->type_name("KEY=VALUE");
  auto* seed_option = run_app->add_option("--seed", seed, "random seed (overrides simulation.seed)")
                          ->check(cellmatrix::cli::whole_number(9223372036854775807u));
  auto* mcs_option = run_app->add_option("--mcs", mcs, "MCS to run (overrides simulation.mcs)")
                         ->check(cellmatrix::cli::whole_number());
  run_app->add_option("--out", run.out, "run folder (default: runs/<scenario name>)");
  run_app->add_flag("--quiet", run.quiet, "no progress output");
  add_max_memory_option(*run_app, max_memory);
  run_app->add_flag("--overwrite", run.overwrite,
                    "replace the run folder --out if it holds a run (it is emptied first)");
  run_app
      ->add_option("--checkpoint-every", run.checkpoint_every,
                   "write RUN_DIR/checkpoint.bin every K MCS (complete state; see --resume)")
      ->check(cellmatrix::cli::whole_number());
  run_app->add_option("--resume", run.resume,
                      "continue the run folder RUN_DIR from its checkpoint.bin (no other options)");

  run_app->footer(
      "Examples:\n  cellmatrix run\n  cellmatrix run scenarios/ch2/network.toml --set "
      "substrate.youngs_modulus=12000 --mcs 2000 --out runs/net12\n  cellmatrix run "
      "scenarios/ch6/branching.toml --checkpoint-every 500\n  cellmatrix run --resume "
      "runs/branching");

  std::string validate_scenario;
  std::vector<std::string> validate_overrides;
  CLI::App* validate_app = app.add_subcommand("validate", "check a scenario without running it");
  validate_app->add_option("scenario", validate_scenario, "scenario TOML file")->required();
  validate_app->add_option("--set", validate_overrides, "override a scenario key: KEY=VALUE");
  add_max_memory_option(*validate_app, max_memory);
  validate_app->footer("Example:\n  cellmatrix validate my.toml --set cpm.temperature=4");

  std::string describe_type;
  CLI::App* describe_app =
      app.add_subcommand("describe", "list registered types and their parameters");
  describe_app->add_option("type", describe_type, "a section or type name (default: all)");
  describe_app->footer(
      "Examples:\n  cellmatrix describe\n  cellmatrix describe durotaxis\n  cellmatrix "
      "describe measures\n  cellmatrix describe solvers");

  cellmatrix::cli::SweepOptions sweep;
  CLI::App* sweep_app = cellmatrix::cli::add_sweep_subcommand(app, sweep);
  add_max_memory_option(*sweep_app, max_memory);

  cellmatrix::cli::AnalyzeOptions analyze;
  CLI::App* analyze_app = app.add_subcommand(
      "analyze", "measures of a run folder's saved lattices: analysis.csv and analysis.json");
  analyze_app->add_option("run_dir", analyze.run_dir, "run folder")->required();
  analyze_app
      ->add_option("--measures", analyze.measures,
                   "comma-separated measure names (default: the scenario's output.metrics)")
      ->delimiter(',');
  analyze_app->add_option("--out", analyze.out,
                          "analysis.csv path (analysis.json beside it); with --tracks-only the "
                          "JSON path");
  analyze_app->add_flag("--tracks-only", analyze.tracks_only,
                        "only the track and metrics.csv measures (D, D from the origin, speed, "
                        "contacts made, H_cum) into analysis.json: no lattice frames needed");
  analyze_app->footer(
      "Examples:\n  cellmatrix analyze runs/network --measures compactness,branch_count\n  "
      "cellmatrix analyze runs/single_cell --tracks-only");

  cellmatrix::cli::MovieOptions movie;
  CLI::App* movie_app = app.add_subcommand(
      "movie", "a movie (MP4 or GIF, through ffmpeg) of a run's frames, or of a sweep's runs");
  movie_app->add_option("dir", movie.dir, "run folder or sweep folder")->required();
  movie_app->add_option("--out", movie.out,
                        "movie file (default: DIR/movie.mp4; .gif makes a GIF)");
  movie_app->add_option("--format", movie.format, "mp4 or gif (default: from --out, else mp4)");
  movie_app->add_option("--fps", movie.fps, "frames per second (default 10)");
  movie_app
      ->add_option("--tile", movie.tile,
                   "sweep: these runs side by side in one movie (default: a movie per run)")
      ->delimiter(',');
  movie_app->footer(
      "Examples:\n  cellmatrix movie runs/default\n  cellmatrix movie runs/default --out "
      "default.gif --fps 5\n  cellmatrix movie runs/sweep --tile 0,1,2,3");

  cellmatrix::cli::ReportOptions report;
  CLI::App* report_app = app.add_subcommand(
      "report", "one self-contained HTML page of a run folder or a sweep folder");
  report_app->add_option("dir", report.dir, "run folder or sweep folder")->required();
  report_app->add_option("--out", report.out, "the page (default: DIR/report.html)");
  report_app->footer("Examples:\n  cellmatrix report runs/default\n  cellmatrix report runs/sweep");

  if (is_unknown_command(app, argc, argv)) return 2;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (!max_memory.empty())
    cellmatrix::set_memory_budget_bytes(*cellmatrix::parse_bytes(max_memory));
  if (*seed_option) run.seed = seed;
  if (*mcs_option) run.mcs = mcs;

  // A scenario file with a [nodal] table is the 1D Nodal/FurinA model (ch. 5), not a CPM run.
  if (run_app->parsed() && cellmatrix::cli::is_nodal_scenario(run.scenario)) {
    return cellmatrix::cli::nodal_run_command(run);
  }
  if (validate_app->parsed() && cellmatrix::cli::is_nodal_scenario(validate_scenario)) {
    return cellmatrix::cli::nodal_validate_command(validate_scenario, validate_overrides);
  }
  if (run_app->parsed()) return cellmatrix::cli::run_command(run);
  if (sweep_app->parsed()) return cellmatrix::cli::sweep_command(sweep);
  if (analyze_app->parsed()) return cellmatrix::cli::analyze_command(analyze);
  if (movie_app->parsed()) return cellmatrix::cli::movie_command(movie);
  if (report_app->parsed()) return cellmatrix::cli::report_command(report);
  if (validate_app->parsed()) {
    return cellmatrix::cli::validate_command(validate_scenario, validate_overrides);
  }
  return cellmatrix::cli::describe_command(describe_type);
}
}  // namespace
