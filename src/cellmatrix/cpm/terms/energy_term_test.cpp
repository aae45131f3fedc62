// The generic test of what [energy.NAME] tables build: for every registered type, on random
// configurations with walls and periodic boundaries and many random copy attempts, every
// energy term's delta_energy() equals total_energy(after) − total_energy(before), with no
// exceptions, and evaluating changes nothing. Copy biases (directional, no H: durotaxis,
// chemotaxis, chemoinhibition, the adhesion centre of the ch. 4 original) have no H to check
// against; check_bias checks what holds for them (evaluation changes nothing, finite,
// repeatable, not always 0) and their values are checked by hand in their own tests. A new
// type only needs a sample configuration in kSamples below (the test fails until it has one).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "cellmatrix/core/tensor.hpp"
#include "cellmatrix/core/validate.hpp"
#include "cellmatrix/cpm/terms/register_terms.hpp"
#include "cellmatrix/cpm/testing.hpp"

namespace cellmatrix {
namespace {

using testing::make_random_state;
using testing::TestLatticeOptions;

// TOML bodies of [energy.<type>] tables exercising each term (kinds: kind1, kind2).
const std::multimap<std::string, std::string> kSamples = {
    {"adhesion",
     R"(J = { "kind1:medium" = 1.25, "kind2:medium" = 3.0, "kind1:kind1" = 2.5,"kind1:kind2" = 0.7, "kind2:kind2" = 4.0 })"},
    {"adhesion",
     R"(J = { "kind1:medium" = 1, "kind2:medium" = 2, "kind1:kind1" = 3,"kind1:kind2" = 4, "kind2:kind2" = 5 }
                    order = 10)"},
    {"adhesion",
     R"(J = { "kind1:medium" = 1, "kind2:medium" = 2, "kind1:kind1" = 3,"kind1:kind2" = 4, "kind2:kind2" = 5 }
                    neighbourhood = "disc"
                    radius = 6.5
                    include_centre = false)"},
    {"area_absolute", "lambda = { kind1 = 50, kind2 = 3.5 }"},
    {"area_relative", "lambda = 500"},
    {"compression", "lambda = { kind1 = 2e-4, kind2 = 1e-2 }"},
    {"cell_matrix_adhesion", "lambda = 600\nhalf_area = { kind1 = 1000, kind2 = 20 }"},
    {"durotaxis", "lambda = 10\nperceived_modulus = 12000"},
    {"durotaxis",
     R"(lambda = { kind1 = 24, kind2 = 5 }
        modulus_field = "modulus"
        stiffening = "stretch_and_compression"
        response = "gaussian"
        site_rule = "target_extension_source_retraction"
        retraction_factor = 2
        cell_cell = "both")"},
    {"chemoinhibition", "field = \"modulus\"\nchi = 0.01\ncell_cell = true"},
    {"chemotaxis", "field = \"modulus\"\nlambda = 0.001"},
    {"adhesion",
     R"(J = { "kind1:medium" = 1, "kind2:medium" = 2, "kind1:kind1" = 3,"kind1:kind2" = 4, "kind2:kind2" = 5 }
                    neighbourhood = "disc"
                    radius = 1.5
                    include_centre = true)"},
};

// Adhesion configurations with include_centre = true (model-spec §2: the original FA code's
// disc r² ≤ 100 also visits the target site): the adhesion term plus the centre bias
// J(τ_s, τ_t), checked by AdhesionWithCentreIsPlainPlusCentrePair and
// AdhesionWithCentreByHand with the J of kSampleJBody (sample_j).
const char kSampleJBody[] =
    R"(J = { "kind1:medium" = 1, "kind2:medium" = 2, "kind1:kind1" = 3,"kind1:kind2" = 4, "kind2:kind2" = 5 })";
double sample_j(KindId a, KindId b) {
  // medium = 0, kind1 = 1, kind2 = 2; J(medium, medium) is never used (no copy is evaluated).
  static const double j[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
  return j[a][b];
}
const std::vector<std::string> kCentreSamples = {
    "neighbourhood = \"disc\"\nradius = 6.5\ninclude_centre = true",
    "neighbourhood = \"disc\"\nradius = 10\ninclude_centre = true",  // the ch. 4 original
    "neighbourhood = \"disc\"\nradius = 1.5\ninclude_centre = true",
};

// The fields a sample may read, for the state's lattice: "strain" (principal strains in
// [−0.2, 0.2], random directions) and "modulus" (E₀ in 1–30 kPa). Halo entries are NaN, so a
// term that reads a field at a periodic halo index instead of its real site fails the checks.
std::unique_ptr<FieldRegistry> sample_fields(const CpmState& state, std::uint64_t seed) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto fields = std::make_unique<FieldRegistry>();
  const LatticeGeometry geometry(state.lattice());
  auto& strain = fields->add<Principal>("strain", geometry, Principal{nan, nan, nan, nan});
  auto& modulus = fields->add<double>("modulus", geometry, nan);
  RandomStream random(seed, 98, 0);
  for (int y = 0; y < geometry.height; ++y) {
    for (int x = 0; x < geometry.width; ++x) {
      const double a = 0.4 * random.uniform() - 0.2;
      const double b = 0.4 * random.uniform() - 0.2;
      const double angle = 3.14159265358979 * random.uniform();
      strain.at(x, y) = Principal{std::max(a, b), std::min(a, b), std::cos(angle), std::sin(angle)};
      modulus.at(x, y) = 1e3 + 29e3 * random.uniform();
    }
  }
  return fields;
}

// A Hamiltonian of what the table builds (its delta_energy and total_energy are the energy
// term's, copy_cost adds the bias). `fields` must outlive it (terms and biases keep
// references to the fields they read).
Hamiltonian build(const std::string& type, const std::string& body, const CpmState& state,
                  FieldRegistry& fields) {
  const EnergyTermFactory* factory = find_energy_term(type);
  if (factory == nullptr) throw std::logic_error("no term " + type);
  const ParamValues values =
      validate_object(toml::parse(body), factory->spec, "sample", "energy." + type);
  Hamiltonian hamiltonian;
  hamiltonian.add(factory->make(values, TermContext{state.lattice(), state.cells(), fields}));
  return hamiltonian;
}

Hamiltonian build(const std::string& type, const std::string& body, const CpmState& state) {
  static FieldRegistry no_fields;
  return build(type, body, state, no_fields);
}

// The random walk of single copies both checks take: up to 600 copy attempts between unlike
// sites, each made on the lattice and kept about half of the time so that the configuration
// wanders. `evaluate(attempt, i)` sees the lattice before the copy and must not change it;
// `after_copy(attempt, i)` sees it after. Stops at the first fatal failure. Returns the number
// of attempts visited.
template <class Evaluate, class AfterCopy>
int walk_copies(CpmState& state, std::uint64_t seed, Evaluate evaluate, AfterCopy after_copy) {
  RandomStream random(seed, 99, 0);
  const Lattice& lattice = state.lattice();
  const auto copy_offsets = Neighbourhood::of_order(2).offsets();
  int checked = 0;
  for (int i = 0; i < 4000 && checked < 600; ++i) {
    const SiteIndex target =
        lattice.index_of_nth(random.below(static_cast<std::uint32_t>(lattice.site_count())));
    const Offset d = copy_offsets[random.below(static_cast<std::uint32_t>(copy_offsets.size()))];
    const SiteIndex source = target + lattice.padded_offset(d);
    const CellId source_cell = lattice.at(source);
    const CellId target_cell = lattice.at(target);
    if (source_cell == kOutsideLattice || source_cell == target_cell) continue;
    const CopyAttempt attempt{source, target, source_cell, target_cell, d.dx, d.dy};

    const auto before_lattice = lattice.snapshot();
    const auto before_version = state.version();
    evaluate(attempt, i);
    if (::testing::Test::HasFatalFailure()) break;
    const bool unchanged =
        lattice.snapshot() == before_lattice && state.version() == before_version;
    EXPECT_TRUE(unchanged) << "evaluation changed the lattice (attempt " << i << ")";
    if (!unchanged) break;
    ++checked;
    state.copy_site(target, source_cell);
    after_copy(attempt, i);
    if (::testing::Test::HasFatalFailure()) break;
    if (random.below(2) == 0) state.copy_site(target, target_cell);
  }
  return checked;
}

// "(x,y)" of a site, for failure messages.
std::string site_text(const Lattice& lattice, SiteIndex site) {
  return "(" + std::to_string(lattice.x_of(site)) + "," + std::to_string(lattice.y_of(site)) + ")";
}

void check_term(const EnergyTerm& term, CpmState state, std::uint64_t seed) {
  double before = 0.0;
  double delta = 0.0;
  const int checked = walk_copies(
      state, seed,
      [&](const CopyAttempt& attempt, int) {
        before = term.total_energy(state);
        delta = term.delta_energy(attempt, state);
      },
      [&](const CopyAttempt& attempt, int i) {
        const double after = term.total_energy(state);
        const double scale = 1.0 + std::abs(before) + std::abs(after);
        ASSERT_NEAR(delta, after - before, 1e-10 * scale)
            << term.name() << " attempt " << i << " target "
            << site_text(state.lattice(), attempt.target);
      });
  EXPECT_GT(checked, 100);
}

// For copy biases: evaluation changes nothing, the bias is finite, repeatable and not always
// 0, on the same random walk of copies as check_term.
void check_bias(const CopyBias& bias, CpmState state, std::uint64_t seed) {
  int nonzero = 0;
  const int checked = walk_copies(
      state, seed,
      [&](const CopyAttempt& attempt, int i) {
        const double delta = bias.bias(attempt, state);
        ASSERT_TRUE(std::isfinite(delta))
            << bias.name() << " attempt " << i << " target "
            << site_text(state.lattice(), attempt.target) << " source offset (" << attempt.dx << ","
            << attempt.dy << ")";
        ASSERT_EQ(bias.bias(attempt, state), delta) << "evaluation is not repeatable";
        nonzero += delta != 0.0 ? 1 : 0;
      },
      [](const CopyAttempt&, int) {});
  EXPECT_GT(checked, 100);
  EXPECT_GT(nonzero, checked / 4);
}

TEST(EnergyTerms, EveryRegisteredTermHasASample) {
  for (const EnergyTermFactory& f : energy_term_registry()) {
    EXPECT_TRUE(kSamples.count(f.spec.type)) << "add a sample for " << f.spec.type;
  }
}

TEST(EnergyTerms, DeltaEqualsDifferenceOfTotals) {
  std::uint64_t seed = 1;
  for (const auto& [type, body] : kSamples) {
    for (Boundary b : {Boundary::kWall, Boundary::kPeriodic}) {
      TestLatticeOptions o;
      o.boundary_x = b;
      o.boundary_y = Boundary::kWall;
      o.width = 26;
      CpmState state = make_random_state(o, seed++);
      const auto fields = sample_fields(state, seed);
      const Hamiltonian built = build(type, body, state, *fields);
      SCOPED_TRACE(type + (b == Boundary::kWall ? " walls" : " periodic-x"));
      ASSERT_FALSE(built.terms().empty() && built.biases().empty()) << "builds nothing";
      for (const auto& term : built.terms()) check_term(*term, state, seed);
      for (const auto& bias : built.biases()) check_bias(*bias, state, seed);
    }
  }
}

TEST(EnergyTerms, AdhesionAtEveryOrder) {
  for (int order = 1; order <= 10; ++order) {
    for (Boundary b : {Boundary::kWall, Boundary::kPeriodic}) {
      TestLatticeOptions o;
      o.boundary_x = o.boundary_y = b;
      CpmState state = make_random_state(o, 100 + order);
      const auto term = build(
          "adhesion",
          R"(J = { "kind1:medium" = 1.5, "kind2:medium" = 2, "kind1:kind1" = 3,"kind1:kind2" = 4.25, "kind2:kind2" = 5 }
                                 order = )" +
              std::to_string(order),
          state);
      SCOPED_TRACE("order " + std::to_string(order));
      check_term(*term.terms().at(0), state, 7);
    }
  }
}

// ΔH by hand: a single kind-1 site at (5,5) in medium, von Neumann adhesion J(c,m) = 2:
// H = 4·2 = 8. Copying it into (6,5) gives a 2-site cell with 6 contacts: ΔH = +4.
TEST(EnergyTerms, AdhesionByHand) {
  TestLatticeOptions o;
  o.cells = 0;
  CpmState state = make_random_state(o, 1);
  const CellId c = state.add_cell(1);
  state.copy_site(state.lattice().index(5, 5), c);
  const auto term = build(
      "adhesion",
      R"(J = { "kind1:medium" = 2, "kind2:medium" = 2, "kind1:kind1" = 3,"kind1:kind2" = 4, "kind2:kind2" = 5 }
                             order = 1)",
      state);
  EXPECT_DOUBLE_EQ(term.total_energy(state), 8.0);
  const CopyAttempt attempt{
      state.lattice().index(5, 5), state.lattice().index(6, 5), c, kMediumCell, -1, 0};
  EXPECT_DOUBLE_EQ(term.delta_energy(attempt, state), 4.0);
}

// include_centre = true: on random walks of copies (walls and periodic), the adhesion term is
// the plain one (the same ΔH and H: verified against H in DeltaEqualsDifferenceOfTotals), the
// centre bias is J(τ_s, τ_t), and the cost the sampler accepts on is ΔH(plain) + J(τ_s, τ_t)
// to the last bit, as the original's loop over the disc and its centre summed it.
TEST(EnergyTerms, AdhesionWithCentreIsPlainPlusCentrePair) {
  std::uint64_t seed = 200;
  for (const std::string& stencil : kCentreSamples) {
    for (Boundary b : {Boundary::kWall, Boundary::kPeriodic}) {
      TestLatticeOptions o;
      o.boundary_x = b;
      o.boundary_y = Boundary::kWall;
      o.width = 26;
      CpmState state = make_random_state(o, seed++);
      const std::string centre_body = std::string(kSampleJBody) + "\n" + stencil;
      std::string plain_body = centre_body;
      plain_body.replace(plain_body.find("include_centre = true"), 21, "include_centre = false");
      const auto centre = build("adhesion", centre_body, state);
      const auto plain = build("adhesion", plain_body, state);
      SCOPED_TRACE(stencil + (b == Boundary::kWall ? " walls" : " periodic-x"));

      RandomStream random(seed, 99, 0);
      const Lattice& lattice = state.lattice();
      const auto copy_offsets = Neighbourhood::of_order(2).offsets();
      const KindId* kind_of = state.cells().kind_table();
      int checked = 0;
      for (int i = 0; i < 4000 && checked < 400; ++i) {
        const SiteIndex target =
            lattice.index_of_nth(random.below(static_cast<std::uint32_t>(lattice.site_count())));
        const Offset d =
            copy_offsets[random.below(static_cast<std::uint32_t>(copy_offsets.size()))];
        const SiteIndex source = target + lattice.padded_offset(d);
        const CellId source_cell = lattice.at(source);
        const CellId target_cell = lattice.at(target);
        if (source_cell == kOutsideLattice || source_cell == target_cell) continue;
        const CopyAttempt attempt{source, target, source_cell, target_cell, d.dx, d.dy};
        const auto before_lattice = lattice.snapshot();
        const auto before_version = state.version();
        if (checked % 50 == 0) {  // H is the same (totals are slow for r = 10 in Debug)
          ASSERT_EQ(centre.total_energy(state), plain.total_energy(state));
        }
        const CopyCost cost = centre.copy_cost(attempt, state);
        ASSERT_EQ(lattice.snapshot(), before_lattice) << "evaluation changed the lattice";
        ASSERT_EQ(state.version(), before_version);
        const double plain_delta = plain.delta_energy(attempt, state);
        const double j = sample_j(kind_of[source_cell], kind_of[target_cell]);
        ASSERT_EQ(cost.delta_energy, plain_delta);
        ASSERT_EQ(cost.bias, j);
        ASSERT_EQ(cost.total, plain_delta + j)
            << "attempt " << i << " target (" << lattice.x_of(target) << "," << lattice.y_of(target)
            << ")";
        ++checked;
        state.copy_site(target, source_cell);
        if (random.below(2) == 0) state.copy_site(target, target_cell);
      }
      EXPECT_GT(checked, 100);
    }
  }
}

// The ch. 4 original by hand: the disc r = 10 has 316 neighbours; with its centre every copy
// costs J(τ_s, τ_t) more.
TEST(EnergyTerms, AdhesionWithCentreByHand) {
  TestLatticeOptions o;
  o.width = o.height = 30;
  o.cells = 0;
  CpmState state = make_random_state(o, 1);
  const Lattice& lattice = state.lattice();
  const CellId c = state.add_cell(1);
  state.copy_site(lattice.index(15, 15), c);
  const std::string disc = std::string(kSampleJBody) + "\nneighbourhood = \"disc\"\nradius = 10";
  const auto plain = build("adhesion", disc, state);
  const auto centre = build("adhesion", disc + "\ninclude_centre = true", state);
  // One site with 316 medium neighbours, J(kind1, medium) = 1.
  EXPECT_DOUBLE_EQ(plain.total_energy(state), 316.0);
  EXPECT_DOUBLE_EQ(centre.total_energy(state), 316.0);
  // Retraction of the site (medium from (16,15)): H → 0.
  const CopyAttempt retract{lattice.index(16, 15), lattice.index(15, 15), kMediumCell, c, 1, 0};
  EXPECT_DOUBLE_EQ(plain.delta_energy(retract, state), -316.0);
  EXPECT_DOUBLE_EQ(centre.copy_cost(retract, state).total, -316.0 + 1.0);
  // Extension into (16,15): two sites with 315 medium neighbours each, H = 630.
  const CopyAttempt extend{lattice.index(15, 15), lattice.index(16, 15), c, kMediumCell, -1, 0};
  EXPECT_DOUBLE_EQ(plain.delta_energy(extend, state), 630.0 - 316.0);
  EXPECT_DOUBLE_EQ(centre.copy_cost(extend, state).total, 630.0 - 316.0 + 1.0);

  // Cell–cell with the disc r = 1 (von Neumann): kind-1 a at (5,5), kind-2 b at (6,5).
  // H = 3·J(1,m) + J(1,2) + 3·J(2,m) = 3 + 4 + 6 = 13; b copied into (5,5): H = 6·J(2,m) = 12.
  CpmState pair = make_random_state(o, 1);
  const CellId a = pair.add_cell(1);
  const CellId b = pair.add_cell(2);
  pair.copy_site(pair.lattice().index(5, 5), a);
  pair.copy_site(pair.lattice().index(6, 5), b);
  const std::string small = std::string(kSampleJBody) + "\nneighbourhood = \"disc\"\nradius = 1";
  const auto small_plain = build("adhesion", small, pair);
  const auto small_centre = build("adhesion", small + "\ninclude_centre = true", pair);
  EXPECT_DOUBLE_EQ(small_centre.total_energy(pair), 13.0);
  const CopyAttempt invade{pair.lattice().index(6, 5), pair.lattice().index(5, 5), b, a, 1, 0};
  EXPECT_DOUBLE_EQ(small_plain.delta_energy(invade, pair), -1.0);
  EXPECT_DOUBLE_EQ(small_centre.copy_cost(invade, pair).total, -1.0 + 4.0);  // + J(kind2, kind1)
}

// include_centre is the disc's option: with an order stencil it is an error, not a no-op.
TEST(EnergyTerms, AdhesionCentreNeedsTheDisc) {
  CpmState state = make_random_state({}, 1);
  try {
    build("adhesion", std::string(kSampleJBody) + "\norder = 10\ninclude_centre = true", state);
    ADD_FAILURE() << "include_centre accepted with an order neighbourhood";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "energy.adhesion.include_centre");
  }
  EXPECT_NO_THROW(build("adhesion", std::string(kSampleJBody) + "\norder = 10", state));
  EXPECT_NO_THROW(
      build("adhesion", std::string(kSampleJBody) + "\norder = 10\ninclude_centre = false", state));
}

// Area terms by hand for a cell of area 40, target 30, gaining one site.
TEST(EnergyTerms, AreaTermsByHand) {
  TestLatticeOptions o;
  o.cells = 0;
  CpmState state = make_random_state(o, 1);
  const CellId c = state.add_cell(1);
  for (int i = 0; i < 40; ++i) state.copy_site(state.lattice().index(i % 10, i / 10), c);
  const CopyAttempt grow{
      state.lattice().index(0, 3), state.lattice().index(0, 4), c, kMediumCell, 0, -1};
  auto delta = [&](const std::string& type, const std::string& body) {
    return build(type, body, state).delta_energy(grow, state);
  };
  EXPECT_DOUBLE_EQ(delta("area_absolute", "lambda = 2"), 2.0 * (11 * 11 - 10 * 10));
  EXPECT_DOUBLE_EQ(delta("area_relative", "lambda = 900"), 900.0 * (121.0 - 100.0) / 900.0);
  EXPECT_DOUBLE_EQ(delta("compression", "lambda = 0.5"), 0.5 * (41 * 41 - 40 * 40));
  EXPECT_DOUBLE_EQ(delta("cell_matrix_adhesion", "lambda = 600\nhalf_area = 1000"),
                   -600.0 * 41 / 1041 + 600.0 * 40 / 1040);
}

TEST(EnergyTerms, PerKindValuesMustCoverEveryKind) {
  CpmState state = make_random_state({}, 1);
  EXPECT_THROW(build("area_absolute", "lambda = { kind1 = 50 }", state), InputError);
  EXPECT_THROW(build("area_absolute", "lambda = { kind1 = 50, kind2 = 1, kind9 = 2 }", state),
               InputError);
  EXPECT_THROW(build("adhesion", R"(J = { "kind1:medium" = 1 })", state), InputError);
}

}  // namespace
}  // namespace cellmatrix
