#include "cellmatrix/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cellmatrix/core/validate.hpp"
#include "cellmatrix/scenario/section_registry.hpp"
#include "cellmatrix/scenario/testing.hpp"

namespace cellmatrix {
namespace {

const char* kSmall = R"(
[simulation]
seed = 3
mcs = 5
[lattice]
width = 40
height = 30
[cpm]
temperature = 2.0
[[kinds]]
name = "a"
target_area = 20
[[kinds]]
name = "b"
target_area = 30
[energy.adhesion]
J = { "a:medium" = 1, "b:medium" = 1, "a:a" = 2, "a:b" = 3, "b:b" = 2 }
[energy.area]
type = "area_absolute"
lambda = { a = 1, b = 2 }
[[init]]
type = "scatter"
kind = "a"
count = 5
seed_area = 4
[[init]]
type = "disc"
kind = "b"
area = 25
center = [5, 5]
)";

TEST(Scenario, DefaultScenarioLoadsAndBuilds) {
  const Scenario s = load_scenario_text(default_scenario_text(), "<default>", ".");
  Simulation sim = build_simulation(s);
  EXPECT_EQ(sim.state().lattice().width(), 300);
  // The original seeding rule gives ≈ density·|region|/A = 0.25·298²/50 ≈ 444 cells; the
  // count is Binomial(88804, 0.005) with sd ≈ 21, so ±105 is a 5-sigma band.
  EXPECT_NEAR(static_cast<double>(sim.state().cells().cell_count() - 1), 444.0, 105.0);
}

TEST(Scenario, SmallScenarioBuildsAndRuns) {
  const Scenario s = load_scenario_text(kSmall, "small.toml", ".");
  EXPECT_EQ(s.seed(), 3u);
  ASSERT_EQ(s.energy().size(), 2u);
  Simulation sim = build_simulation(s);
  EXPECT_EQ(sim.state().cells().cell_count(), 7u);  // medium + 5 + 1
  EXPECT_EQ(sim.state().cells().area(6), 25);
  sim.run(s.mcs());
  EXPECT_EQ(sim.mcs(), 5);
  EXPECT_EQ(sim.cpm_sweep()->totals().attempts, 5u * 40 * 30);
}

TEST(Scenario, OverridesSeedAndMcsApply) {
  ScenarioOptions options;
  options.overrides = {"cpm.temperature=7.5", "init.1.area=30"};
  options.seed = 99;
  options.mcs = 2;
  const Scenario s = load_scenario_text(kSmall, "small.toml", ".", options);
  EXPECT_EQ(s.seed(), 99u);
  EXPECT_EQ(s.mcs(), 2);
  EXPECT_DOUBLE_EQ(s.cpm().real("temperature"), 7.5);
  EXPECT_EQ(s.init()[1].values.integer("area"), 30);
}

TEST(Scenario, ResolvedScenarioRoundTripsToTheSameScenario) {
  const Scenario s = load_scenario_text(kSmall, "small.toml", ".");
  const std::string text = format_toml(s.resolved());
  const Scenario again = load_scenario_text(text, "resolved.toml", ".");
  EXPECT_EQ(format_toml(again.resolved()), text);
  EXPECT_NE(text.find("sampler = 'boundary'"), std::string::npos);  // defaults filled in
}

void expect_error(const std::string& text, const std::string& message_part, int line) {
  try {
    build_simulation(load_scenario_text(text, "bad.toml", "."));
    FAIL() << "no error for: " << message_part;
  } catch (const InputError& e) {
    EXPECT_NE(e.located_message().find(message_part), std::string::npos) << e.located_message();
    EXPECT_EQ(e.line(), line) << e.located_message();
  }
}

TEST(Scenario, ErrorsNameFileLineAndKey) {
  expect_error("[lattice]\nwidth = 10\nheight = 10\n[cpm]\ntemprature = 1\n",
               "bad.toml:5: unknown key 'cpm.temprature' (did you mean 'cpm.temperature'?)", 5);
  expect_error("[lattice]\nwidth = 10\nheight = 10\n[energy.x]\ntype = \"adhesionn\"\n",
               "unknown type 'adhesionn' in 'energy.x' (did you mean 'adhesion'?)", 5);
  expect_error("[latice]\nwidth = 10\n", "unknown section 'latice' (did you mean 'lattice'?)", 1);
  expect_error("[lattice]\nwidth = 10\n", "missing required key 'lattice.height'", 1);
  expect_error("[lattice]\nwidth = 10\nheight = 10\n[cpm]\ntemperature = -1\n", "out of range", 5);
  expect_error(
      "[lattice]\nwidth = 10\nheight = 10\n[[kinds]]\nname = \"a\"\n[energy.area]\n"
      "type = \"area_absolute\"\nlambda = { b = 1 }\n",
      "unknown cell kind 'b'", 8);
  expect_error("[lattice]\nwidth = 10\nheight = 10\n[[init]]\ntype = \"disc\"\nkind = \"x\"\n",
               "unknown cell kind 'x'", 6);
}

// [[expected]] ranges: a known measure, low <= high and a source; they reach the resolved
// scenario (the report reads them from the run folder) and change nothing else.
TEST(Scenario, ExpectedRangesAreCheckedAndKept) {
  const std::string head = "[lattice]\nwidth = 10\nheight = 10\n[[expected]]\n";
  expect_error(head + "measure = \"cells.araa\"\nlow = 1\nhigh = 2\nsource = \"fig\"\n",
               "unknown measure 'cells.araa' in 'expected.0.measure' (did you mean "
               "'cells.area'?)",
               5);
  expect_error(head + "measure = \"metrics.compactness\"\nlow = 2\nhigh = 1\nsource = \"f\"\n",
               "'expected.0.high' must be at least 'expected.0.low'", 7);
  expect_error(head + "measure = \"cells.area\"\nlow = 1\nhigh = 2\nsource = \"\"\n",
               "say where the range comes from", 8);
  expect_error(head + "measure = \"cells.area\"\nlow = 1\nsource = \"fig\"\n",
               "missing required key 'expected.0.high'", 4);
  const Scenario s =
      load_scenario_text(std::string(kSmall) +
                             "[[expected]]\nmeasure = \"metrics.compactness\"\nlow = 0.2\n"
                             "high = 0.4\nfrom_mcs = 100\nsource = \"fig. 2.5\"\n",
                         "small.toml", ".");
  const std::string text = format_toml(s.resolved());
  EXPECT_NE(text.find("[[expected]]"), std::string::npos) << text;
  EXPECT_NE(text.find("measure = 'metrics.compactness'"), std::string::npos) << text;
  EXPECT_NE(text.find("from_mcs = 100"), std::string::npos) << text;
}

// A solver key the chosen solver does not read is refused (it was silently ignored), at its
// line; the solvers that read it accept it.
TEST(Scenario, SolverKeysMustBeReadByTheSolver) {
  const std::string base = "[lattice]\nwidth = 10\nheight = 10\n[substrate]\n";
  expect_error(base + "solver = \"direct\"\ntolerance = 1e-6\n",
               "bad.toml:6: 'substrate.tolerance' is not read by solver 'direct' (only by "
               "multigrid, jacobi_pcg)",
               6);
  expect_error(base + "solver = \"direct\"\nmax_iterations = 5\n",
               "'substrate.max_iterations' is not read by solver 'direct'", 6);
  for (const char* solver : {"multigrid", "jacobi_pcg"}) {
    EXPECT_NO_THROW(load_scenario_text(
        base + "solver = \"" + solver + "\"\ntolerance = 1e-6\nmax_iterations = 50\n", "ok.toml",
        "."))
        << solver;
  }
  ScenarioOptions set;
  set.overrides = {"substrate.tolerance=1e-6"};
  EXPECT_THROW(load_scenario_text(base + "solver = \"direct\"\n", "set.toml", ".", set),
               InputError);
}

const char* kSubstrate = R"(
[lattice]
width = 50
height = 20
spacing = 2.5
[[kinds]]
name = "cell"
target_area = 50
[energy.durotaxis]
lambda = 10
[substrate]
youngs_modulus = 6000
modulus = "gradient"
gradient_slope = 20        # Pa/µm
gradient_origin = 25       # µm: element 10
)";

// A substrate without traction (a static stretch) is solved when the run starts, not when the
// simulation is built: `validate` only builds, and a 400² direct solve made it take a minute
// (found by the mutation fuzzer, ch3/confluent without its [traction]).
TEST(Scenario, AStaticSubstrateIsSolvedWhenTheRunStartsNotWhenBuilt) {
  const std::string stretched = std::string(kSubstrate) +
                                "boundary = \"stretch\"\nstretch_stress = 100\n[[init]]\n"
                                "type = \"disc\"\nkind = \"cell\"\narea = 20\ncenter = [25, 10]\n";
  Simulation sim = build_simulation(load_scenario_text(stretched, "static.toml", "."));
  ASSERT_NE(sim.substrate(), nullptr);
  EXPECT_EQ(sim.substrate()->solves(), 0);
  sim.run(0);
  EXPECT_EQ(sim.substrate()->solves(), 1);
  sim.run(2);
  EXPECT_EQ(sim.substrate()->solves(), 1);  // the load never changes
}

// A cyclic stretch is solved every MCS: after MCS m the strain field is the free plate's
// uniaxial strain s(m)/E (uniform E, no traction), s(m) = σ_static + σ_cyclic·w(m/P); the
// phase list leads with the stretch.
TEST(Scenario, CyclicStretchIsSolvedEveryMcsAtItsStress) {
  const std::string cyclic = R"(
[lattice]
width = 24
height = 20
spacing = 2.5
[[kinds]]
name = "cell"
target_area = 20
[energy.durotaxis]
lambda = 10
[substrate]
youngs_modulus = 10000
solver = "direct"
boundary = "stretch"
stretch_stress = 100
stretch_cyclic_stress = 400
stretch_waveform = "triangle"
stretch_period_mcs = 4
[[init]]
type = "disc"
kind = "cell"
area = 12
center = [12, 10]
)";
  Simulation sim = build_simulation(load_scenario_text(cyclic, "cyclic.toml", "."));
  const std::vector<std::string> phases = sim.phase_names();
  ASSERT_GE(phases.size(), 4u);
  EXPECT_EQ(phases[0], "stretch");
  EXPECT_EQ(phases[1], "solve");
  EXPECT_EQ(phases[2], "strain");
  const auto& strain = sim.fields().read<SymTensor2>("strain_tensor");
  // Triangle of period 4 from 100 Pa: MCS 0 → 100, 1 → 300, 2 → 500, 3 → 300, 4 → 100.
  for (double expected_pa : {100.0, 300.0, 500.0, 300.0, 100.0}) {
    sim.run(1);
    EXPECT_NEAR(strain.at(5, 5).yy, expected_pa / 10000.0, 1e-9) << sim.mcs();
  }
  EXPECT_EQ(sim.substrate()->solves(), 5);
}

// A viscoelastic substrate needs the time of an MCS; with τ = 0 it is the elastic one.
TEST(Scenario, ViscoelasticSubstrateNeedsATimeScale) {
  const std::string base = std::string(kSubstrate) + "rheology = \"zener\"\nrelaxation_time = 60\n";
  expect_error(base, "bad.toml:16: 'substrate.rheology' = \"zener\" needs the time of one MCS", 16);
  const std::string timed = "[simulation]\nseconds_per_mcs = 10\n" + base;
  Simulation sim = build_simulation(load_scenario_text(timed, "visco.toml", "."));
  ASSERT_NE(sim.substrate()->viscoelasticity(), nullptr);
  EXPECT_DOUBLE_EQ(sim.substrate()->viscoelasticity()->params().time_step_s, 10.0);
  // No traction: a substrate with memory is solved every MCS (it would creep under a load).
  sim.run(3);
  EXPECT_EQ(sim.substrate()->solves(), 3);
  ScenarioOptions elastic;
  elastic.overrides = {"substrate.relaxation_time=0"};
  Simulation none = build_simulation(load_scenario_text(timed, "visco.toml", ".", elastic));
  EXPECT_EQ(none.substrate()->viscoelasticity(), nullptr);
}

// A hyperelastic material reads its own keys; keys it does not read, and the combinations not
// built (memory, remodelling, uniform-E stresses), are errors at their line. A static stretch of
// the power-law matrix is solved once, by Newton, when the run starts.
TEST(Scenario, HyperelasticMaterialKeys) {
  const std::string base = "[lattice]\nwidth = 10\nheight = 10\n[substrate]\n";
  expect_error(base + "material_stiffening_strain = 0.2\n",
               "bad.toml:5: 'substrate.material_stiffening_strain' is not read by material = "
               "\"linear\"",
               5);
  expect_error(base + "material = \"neo_hookean\"\nmaterial_stiffening_exponent = 2\n",
               "bad.toml:6: 'substrate.material_stiffening_exponent' is not read by material = "
               "\"neo_hookean\"",
               6);
  const std::string power = base + "material = \"power_stiffening\"\n";
  expect_error("[simulation]\nseconds_per_mcs = 10\n" + power +
                   "rheology = \"zener\"\nrelaxation_time = 60\n",
               "bad.toml:8: 'substrate.rheology' with material = \"power_stiffening\": a "
               "hyperelastic substrate with memory is not built",
               8);
  expect_error(power + "remodelling_rate = 0.1\n", "'substrate.remodelling_rate' with material", 6);
  expect_error(power + "stress_modulus = \"uniform\"\n", "'substrate.stress_modulus' with material",
               6);
  const std::string stretched = power +
                                "material_stiffening_strain = 0.05\nboundary = \"stretch\"\n"
                                "stretch_stress = 1000\nsolver = \"direct\"\n";
  Simulation sim = build_simulation(load_scenario_text(stretched, "power.toml", "."));
  const HyperelasticSolver* newton = sim.substrate()->hyperelasticity();
  ASSERT_NE(newton, nullptr);
  EXPECT_EQ(newton->params().law, StiffeningLaw::kPower);
  EXPECT_DOUBLE_EQ(newton->params().stiffening_strain, 0.05);
  sim.run(1);
  EXPECT_EQ(sim.substrate()->solves(), 1);
  EXPECT_GE(newton->total_newton_iterations(), 2);
  // Every hyperelastic choice of `material` builds its own law.
  for (const char* material : {"neo_hookean", "power_stiffening", "exponential_stiffening"}) {
    const Simulation other = build_simulation(
        load_scenario_text(base + "material = \"" + material + "\"\n", "material.toml", "."));
    ASSERT_NE(other.substrate()->hyperelasticity(), nullptr) << material;
    EXPECT_EQ(stiffening_law_name(other.substrate()->hyperelasticity()->params().law), material);
  }
  // Stiffer than the linear substrate's σ/E = 0.1 along the stretch.
  const double strain = sim.fields().read<SymTensor2>("strain_tensor").at(5, 5).yy;
  EXPECT_GT(strain, 0.0);
  EXPECT_LT(strain, 0.08);
}

TEST(Scenario, StretchKeysNeedAStretchBoundary) {
  const std::string base = "[lattice]\nwidth = 10\nheight = 10\n[substrate]\n";
  expect_error(base + "stretch_cyclic_stress = 100\n",
               "bad.toml:5: 'substrate.stretch_cyclic_stress' needs boundary = \"stretch\"", 5);
  EXPECT_NO_THROW(load_scenario_text(
      base + "boundary = \"stretch\"\nstretch_cyclic_stress = 100\nstretch_biaxial_ratio = 1\n",
      "ok.toml", "."));
}

// E(x) = max(1 Pa, E₀ + slope·(x − x₀)) per element, x = i·Δx (thesis §4.4.5).
TEST(Scenario, StiffnessGradientPerElement) {
  Simulation sim = build_simulation(load_scenario_text(kSubstrate, "gradient.toml", "."));
  const auto& e = sim.fields().get<double>("youngs_modulus");
  EXPECT_DOUBLE_EQ(e.at(10, 3), 6000.0);
  EXPECT_DOUBLE_EQ(e.at(20, 3), 6000.0 + 20 * 25.0);
  ScenarioOptions steep;
  steep.overrides = {"substrate.gradient_slope=-1000"};
  Simulation clamped =
      build_simulation(load_scenario_text(kSubstrate, "gradient.toml", ".", steep));
  EXPECT_DOUBLE_EQ(clamped.fields().get<double>("youngs_modulus").at(40, 0), 1.0);
}

// A modulus map from CSV (first line = top row), and its errors with file and line.
TEST(Scenario, ModulusFileAndItsErrors) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "modulus";
  std::filesystem::create_directories(dir);
  std::string top(49, ','), text;
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 50; ++x) text += (x ? "," : "") + std::to_string(y == 0 ? 9000 : 3000);
    text += "\n";
  }
  std::ofstream(dir / "e.csv") << text;
  ScenarioOptions options;
  options.overrides = {"substrate.modulus=file", "substrate.modulus_file=e.csv"};
  Simulation sim =
      build_simulation(load_scenario_text(kSubstrate, "m.toml", dir.string(), options));
  EXPECT_DOUBLE_EQ(sim.fields().get<double>("youngs_modulus").at(7, 19), 9000.0);  // top row
  EXPECT_DOUBLE_EQ(sim.fields().get<double>("youngs_modulus").at(7, 0), 3000.0);
  std::ofstream(dir / "bad.csv") << "1,2\n3,-4\n";
  options.overrides = {"substrate.modulus=file", "substrate.modulus_file=bad.csv"};
  try {
    build_simulation(load_scenario_text(kSubstrate, "m.toml", dir.string(), options));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(e.located_message().find("bad.csv:2: Young's modulus must be > 0 Pa"),
              std::string::npos)
        << e.located_message();
  }
}

// A [fields.NAME] table adds the field and its phase before the CPM sweep; it starts at
// start_mcs and then accumulates what the cells secrete.
TEST(Scenario, ChemicalFieldPhaseRunsFromItsStart) {
  const std::string text = R"(
[lattice]
width = 40
height = 40
spacing = 2.0
[[kinds]]
name = "epi"
target_area = 50
[energy.inhibition]
type = "chemoinhibition"
field = "c"
chi = 250
[fields.c]
secretion = 5e-4
decay = 5e-3
start_mcs = 2
[[init]]
type = "disc"
kind = "epi"
area = 50
)";
  Simulation sim = build_simulation(load_scenario_text(text, "field.toml", "."));
  const auto names = sim.phase_names();
  ASSERT_EQ(names.size(), 2u);
  EXPECT_EQ(names[0], "field:c");
  EXPECT_EQ(names[1], "cpm_sweep");
  const auto& c = sim.fields().get<double>("c");
  sim.run(2);
  EXPECT_EQ(c.at(20, 20), 0.0);  // not started yet
  sim.run(1);
  EXPECT_GT(c.at(20, 20), 0.0);
  // An unstable explicit step is refused at load time, naming the key.
  ScenarioOptions options;
  options.overrides = {"fields.c.time_step=5"};
  const std::string error = build_error(load_scenario_text(text, "field.toml", ".", options));
  EXPECT_NE(error.find("fields.c.time_step"), std::string::npos) << error;
}

}  // namespace
}  // namespace cellmatrix

namespace cellmatrix {
namespace {

// The loader reads every section from the registry: a section of the wrong shape is refused
// with the shape in the message, for each of them, with no per-section code in the test.
TEST(SectionRegistry, EverySectionRefusesTheWrongShape) {
  for (const SectionEntry& section : section_registry()) {
    // A value in place of the section, in a scenario that has only a [lattice] besides.
    std::string scenario = section.name + " = 5\n[lattice]\nwidth = 10\nheight = 10\n";
    if (section.name == "lattice") scenario = "lattice = 5\n";
    try {
      (void)load_scenario_text(scenario, "shape.toml", ".");
      ADD_FAILURE() << section.name << " = 5 was accepted";
    } catch (const InputError& e) {
      const std::string message = e.what();
      const std::string expected = section.shape == SectionShape::kArray ? "array of tables"
                                   : section.shape == SectionShape::kNamedTables
                                       ? "a table of [" + section.name + ".NAME] tables"
                                       : "must be a table";
      EXPECT_NE(message.find(expected), std::string::npos) << section.name << ": " << message;
      EXPECT_EQ(e.key(), section.name) << message;
      EXPECT_EQ(e.line(), 1) << message;
    }
  }
}

// Every section of the registry that a scenario has comes back from resolved() under its own
// name, and the resolved scenario reads back to the same resolved text.
TEST(SectionRegistry, ResolvedHoldsEverySectionOnce) {
  const std::string text = std::string(kSmall) + R"(
[substrate]
youngs_modulus = 10000
[traction]
type = "fma"
[fields.inhibitor]
diffusion = 1e-12
[yield]
type = "focal_adhesion"
[[outputs]]
type = "frames"
every = 2
)";
  const Scenario s = load_scenario_text(text, "all.toml", ".");
  const toml::table resolved = s.resolved();
  std::vector<std::string> keys;
  for (const auto& [key, node] : resolved) keys.emplace_back(key.str());
  for (const SectionEntry& section : section_registry()) {
    const bool present = !s.objects(section.name).empty();
    EXPECT_EQ(resolved.contains(section.name), present) << section.name;
  }
  EXPECT_EQ(s.sections.size(), keys.size());
  const Scenario again = load_scenario_text(format_toml(resolved), "again.toml", ".");
  EXPECT_EQ(format_toml(again.resolved()), format_toml(resolved));
}

// A section that needs another names what it needs, at its own line.
TEST(SectionRegistry, NeedsAreReportedAtTheSection) {
  try {
    (void)load_scenario_text(std::string(kSmall) + "[traction]\ntype = \"fma\"\n", "t.toml", ".");
    ADD_FAILURE() << "[traction] without [substrate] was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "traction");
    EXPECT_NE(std::string(e.what()).find("needs a [substrate]"), std::string::npos) << e.what();
  }
}

// The sections' hooks put the phases of one MCS in stage order whatever the file order:
// mechanics (stall forces, adhesion growth, solve, strains) → chemistry → CPM sweep →
// re-seeding (simulation_parts.hpp). The file lists [fields] and [adhesions] before the
// substrate and traction, the reverse of the schedule.
TEST(Scenario, PhasesFollowTheStagesNotTheFileOrder) {
  const std::string text = R"(
[fields.c]
secretion = 5e-4
decay = 5e-3
[adhesions]
preset = "original"
[lattice]
width = 30
height = 30
spacing = 2.5
[[kinds]]
name = "cell"
target_area = 0
[energy.compression]
lambda = 2e-4
[yield]
type = "focal_adhesion"
lambda = 4
[traction]
type = "fma"
[substrate]
youngs_modulus = 10000
[[init]]
type = "disc"
kind = "cell"
area = 50
)";
  Simulation sim = build_simulation(load_scenario_text(text, "stages.toml", "."));
  const std::vector<std::string> expected = {"stall_forces", "adhesions", "solve", "strain",
                                             "field:c",      "cpm_sweep", "reseed"};
  EXPECT_EQ(sim.phase_names(), expected);
  ASSERT_NE(sim.adhesions(), nullptr);
  ASSERT_NE(sim.substrate(), nullptr);
  sim.run(2);  // the wired phases run together
  EXPECT_EQ(sim.mcs(), 2);
}

}  // namespace
}  // namespace cellmatrix
