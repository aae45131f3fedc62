// The focal-adhesion yield (eq. 4.3, 4.12, 4.13 with model-spec §0's corrections) by hand: Y
// for several (N, g) states, both denominators, M1 and M2, the unit invariance, which copies
// pay it, the factory and its field errors, and the acceptance exp(−(ΔH + Y)/T) measured with
// the plain sampler (eq. 4.1).
#include "cellmatrix/cpm/terms/yield_energy.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "cellmatrix/core/tensor.hpp"
#include "cellmatrix/core/validate.hpp"
#include "cellmatrix/cpm/hamiltonian.hpp"
#include "cellmatrix/cpm/metropolis_sampler.hpp"
#include "cellmatrix/cpm/terms/register_yield.hpp"
#include "cellmatrix/cpm/testing.hpp"

namespace cellmatrix {
namespace {

using testing::ConstantCostTerm;
using testing::copy_attempt;
using testing::empty_strip;
using testing::make_random_state;
using testing::TestLatticeOptions;

const double kNan = std::numeric_limits<double>::quiet_NaN();

// "adhesion_size" and "hydrostatic_stress" fields for `state` (real sites = the given values,
// halo entries NaN so that a read at a halo index shows), and a Principal field "strain".
struct Fields {
  std::unique_ptr<FieldRegistry> registry = std::make_unique<FieldRegistry>();
  SiteField<double>* adhesion = nullptr;
  SiteField<double>* stress = nullptr;

  Fields(const Lattice& lattice, double n, double g) {
    const LatticeGeometry geometry(lattice);
    adhesion = &registry->add<double>("adhesion_size", geometry, kNan);
    stress = &registry->add<double>("hydrostatic_stress", geometry, kNan);
    registry->add<Principal>("strain", geometry);
    for (int y = 0; y < geometry.height; ++y) {
      for (int x = 0; x < geometry.width; ++x) {
        adhesion->at(x, y) = n;
        stress->at(x, y) = g;
      }
    }
  }
};

std::unique_ptr<YieldEnergy> make_yield(const std::string& body, const CpmState& state,
                                        FieldRegistry& fields) {
  const YieldFactory* factory = find_yield("focal_adhesion");
  if (factory == nullptr) throw std::logic_error("focal_adhesion is not registered");
  const ParamValues values =
      validate_object(toml::parse(body), factory->spec, "test.toml", "yield");
  return factory->make(values, TermContext{state.lattice(), state.cells(), fields});
}

// A 12×10 lattice with a kind-1 cell `a` at (4,4), (5,4) and a kind-2 cell `b` at (6,4).
struct Bench {
  CpmState state;
  Fields fields;
  CellId a = 0;
  CellId b = 0;

  explicit Bench(Boundary boundary_x = Boundary::kWall)
      : state(make_random_state(empty_strip(boundary_x), 1)), fields(state.lattice(), 0.0, 0.0) {
    a = state.add_cell(1);
    b = state.add_cell(2);
    state.copy_site(site(4, 4), a);
    state.copy_site(site(5, 4), a);
    state.copy_site(site(6, 4), b);
  }
  SiteIndex site(int x, int y) const { return state.lattice().index(x, y); }
  // σ(source) = from is copied into target (tx, ty); source = target + (dx, dy).
  CopyAttempt copy(int tx, int ty, int dx, int dy, CellId from, CellId into) const {
    return copy_attempt(state.lattice(), tx, ty, dx, dy, from, into);
  }
  std::unique_ptr<YieldEnergy> yield(const std::string& body) const {
    return make_yield(body, state, *fields.registry);
  }
};

// The formula alone: Y(N, g) for the defaults λ_N = 4, N₀ = 50, N_h = 200, σ_h = 5000 Pa.
double y_of(const std::string& body, double n, double g) {
  Bench s;
  const auto yield = s.yield(body);
  return dynamic_cast<const FocalAdhesionYield&>(*yield).yield_of(n, g);
}

const std::string kM1 = "reinforcement = 0";
const std::string kM2 = "reinforcement = 1";
const std::string kM1Thesis = "reinforcement = 0\ndenominator = \"thesis\"";
const std::string kM2Thesis = "reinforcement = 1\ndenominator = \"thesis\"";

TEST(FocalAdhesionYield, IsRegisteredWithEveryParameter) {
  const YieldFactory* factory = find_yield("focal_adhesion");
  ASSERT_NE(factory, nullptr);
  EXPECT_EQ(find_yield("nothing"), nullptr);
  ASSERT_EQ(yield_registry().size(), 1u);
  for (const char* key : {"lambda", "nascent_size", "half_size", "stress_half", "reinforcement",
                          "denominator", "adhesion_field", "stress_field"}) {
    bool found = false;
    for (const ParamSpec& p : factory->spec.params) found = found || p.key == key;
    EXPECT_TRUE(found) << key;
  }
  // The defaults of table 4.1 / the original code.
  Bench s;
  const auto yield = s.yield("");
  const auto& p = dynamic_cast<const FocalAdhesionYield&>(*yield).params();
  EXPECT_EQ(yield->name(), "focal_adhesion");
  EXPECT_EQ(p.lambda, 4.0);
  EXPECT_EQ(p.nascent_size, 50.0);
  EXPECT_EQ(p.half_size, 200.0);
  EXPECT_EQ(p.stress_half, 5000.0);
  EXPECT_EQ(p.reinforcement, 1.0);
  EXPECT_EQ(p.denominator, YieldDenominator::kOriginal);
}

// No adhesion beyond a nascent one, no yield: N ≤ N₀ → 0 whatever the stress.
TEST(FocalAdhesionYield, NothingUpToTheNascentSize) {
  for (const std::string& body : {kM1, kM2, kM1Thesis, kM2Thesis}) {
    for (double n : {0.0, 10.0, 49.999, 50.0}) {
      for (double g : {0.0, 5000.0, 1e6}) EXPECT_EQ(y_of(body, n, g), 0.0) << body << " N " << n;
    }
    EXPECT_EQ(y_of(body, kNan, 0.0), 0.0);
    EXPECT_GT(y_of(body, 50.001, 0.0), 0.0);
  }
}

// Original denominator D = N_h − 2N₀ + N = 100 + N; M1: Y = 4(N − 50)/(100 + N).
TEST(FocalAdhesionYield, OriginalDenominatorByHand) {
  EXPECT_DOUBLE_EQ(y_of(kM1, 60.0, 0.0), 4.0 * 10.0 / 160.0);    // 0.25
  EXPECT_DOUBLE_EQ(y_of(kM1, 150.0, 0.0), 4.0 * 100.0 / 250.0);  // 1.6
  EXPECT_DOUBLE_EQ(y_of(kM1, 200.0, 0.0), 2.0);                  // λ_N/2 at N = N_h
  EXPECT_DOUBLE_EQ(y_of(kM1, 390.0, 0.0), 4.0 * 340.0 / 490.0);  // N_b of the original
  // M1 ignores the stress.
  EXPECT_DOUBLE_EQ(y_of(kM1, 150.0, 5000.0), 1.6);
  // Other parameters: λ_N = 10, N₀ = 20, N_h = 100: D = 60 + N.
  EXPECT_DOUBLE_EQ(
      y_of("reinforcement = 0\nlambda = 10\nnascent_size = 20\nhalf_size = 100", 80.0, 0.0),
      10.0 * 60.0 / 140.0);
}

// Thesis denominator D = N_h + N = 200 + N; M1: Y = 4(N − 50)/(200 + N).
TEST(FocalAdhesionYield, ThesisDenominatorByHand) {
  EXPECT_DOUBLE_EQ(y_of(kM1Thesis, 60.0, 0.0), 4.0 * 10.0 / 260.0);
  EXPECT_DOUBLE_EQ(y_of(kM1Thesis, 150.0, 0.0), 4.0 * 100.0 / 350.0);
  EXPECT_DOUBLE_EQ(y_of(kM1Thesis, 200.0, 0.0), 1.5);  // λ(N_h − N₀)/(2N_h)
  EXPECT_LT(y_of(kM1Thesis, 150.0, 0.0), y_of(kM1, 150.0, 0.0));
  // N_h < N₀ is allowed here (D = N_h + N > 0 for N > N₀).
  EXPECT_DOUBLE_EQ(y_of("reinforcement = 0\ndenominator = \"thesis\"\nhalf_size = 10", 60.0, 0.0),
                   4.0 * 10.0 / 70.0);
}

// M2 (eq. 4.13): factor 1 + p·g/(σ_h + g), g = max(0, hydrostatic stress), σ_h = 5000 Pa.
TEST(FocalAdhesionYield, StressReinforcementByHand) {
  EXPECT_DOUBLE_EQ(y_of(kM2, 150.0, 0.0), 1.6);
  EXPECT_DOUBLE_EQ(y_of(kM2, 150.0, 5000.0), 1.6 * 1.5);
  EXPECT_DOUBLE_EQ(y_of(kM2, 150.0, 15000.0), 1.6 * 1.75);
  EXPECT_DOUBLE_EQ(y_of(kM2, 150.0, 1000.0), 1.6 * (1.0 + 1000.0 / 6000.0));
  EXPECT_DOUBLE_EQ(y_of(kM2, 150.0, -3000.0), 1.6);  // compression: g = 0 (eq. 4.12)
  EXPECT_DOUBLE_EQ(y_of(kM2, 40.0, 5000.0), 0.0);
  EXPECT_DOUBLE_EQ(y_of("reinforcement = 0.5", 150.0, 5000.0), 1.6 * 1.25);
  EXPECT_DOUBLE_EQ(y_of("stress_half = 1000", 150.0, 1000.0), 1.6 * 1.5);
  EXPECT_DOUBLE_EQ(y_of(kM2Thesis, 200.0, 5000.0), 1.5 * 1.5);
  // The reinforcement saturates at 1 + p.
  EXPECT_NEAR(y_of(kM2, 150.0, 1e12), 3.2, 1e-7);
}

// Y depends on N, N₀ and N_h only through their ratios: the thesis's unscaled integrins
// (N₀ = 5000, N_h = 20000) give the same Y as the original's units of 100.
TEST(FocalAdhesionYield, SameYieldInThesisIntegrinUnits) {
  const std::string unscaled = "nascent_size = 5000\nhalf_size = 20000\n";
  for (const std::string& model : {kM1, kM2, kM1Thesis, kM2Thesis}) {
    for (double n : {60.0, 150.0, 390.0}) {
      EXPECT_NEAR(y_of(unscaled + model, 100.0 * n, 2000.0), y_of(model, n, 2000.0), 1e-12)
          << model << " N " << n;
    }
  }
}

// Which copies pay Y: only a cell site retracting into the matrix (target a cell, source
// medium), with N and g read at the target.
TEST(FocalAdhesionYield, OnlyRetractionsIntoTheMatrix) {
  Bench s;
  s.fields.adhesion->at(5, 4) = 150.0;
  s.fields.stress->at(5, 4) = 5000.0;
  s.fields.adhesion->at(5, 5) = 150.0;  // a medium site: has no adhesion to break
  s.fields.stress->at(5, 5) = 5000.0;
  s.fields.adhesion->at(6, 4) = 300.0;
  for (const std::string& body : {kM1, kM2}) {
    const auto yield = s.yield(body);
    const double expected = body == kM1 ? 1.6 : 2.4;
    // Retractions of (5,4) into the medium, from every medium neighbour.
    for (const Offset d : {Offset{0, 1}, Offset{0, -1}, Offset{1, 1}, Offset{-1, -1}}) {
      EXPECT_DOUBLE_EQ(yield->yield_energy(s.copy(5, 4, d.dx, d.dy, kMediumCell, s.a), s.state),
                       expected)
          << body;
    }
    // Extension of a into (5,5) (N there is irrelevant): 0.
    EXPECT_EQ(yield->yield_energy(s.copy(5, 5, 0, -1, s.a, kMediumCell), s.state), 0.0);
    // Cell–cell copies, both ways: 0.
    EXPECT_EQ(yield->yield_energy(s.copy(5, 4, 1, 0, s.b, s.a), s.state), 0.0);
    EXPECT_EQ(yield->yield_energy(s.copy(6, 4, -1, 0, s.a, s.b), s.state), 0.0);
    // Medium into medium (never evaluated): 0.
    EXPECT_EQ(yield->yield_energy(s.copy(5, 5, 0, 1, kMediumCell, kMediumCell), s.state), 0.0);
    // The target's N, not the source's: (4,4) has N = 0 ≤ N₀.
    EXPECT_EQ(yield->yield_energy(s.copy(4, 4, 0, 1, kMediumCell, s.a), s.state), 0.0);
    // The other cell's site: N = 300, g = 0.
    EXPECT_DOUBLE_EQ(yield->yield_energy(s.copy(6, 4, 1, 0, kMediumCell, s.b), s.state),
                     4.0 * 250.0 / 400.0);
  }
}

// The fields are read at every evaluation (the FA dynamics and the substrate rewrite them).
TEST(FocalAdhesionYield, ReadsTheFieldsLive) {
  Bench s;
  const auto yield = s.yield(kM2);
  const CopyAttempt retract = s.copy(5, 4, 0, 1, kMediumCell, s.a);
  EXPECT_EQ(yield->yield_energy(retract, s.state), 0.0);
  s.fields.adhesion->at(5, 4) = 150.0;
  EXPECT_DOUBLE_EQ(yield->yield_energy(retract, s.state), 1.6);
  s.fields.stress->at(5, 4) = 5000.0;
  EXPECT_DOUBLE_EQ(yield->yield_energy(retract, s.state), 2.4);
}

// A retraction from a periodic halo source reads only the (real) target: the halo entries of
// the fields are NaN.
TEST(FocalAdhesionYield, PeriodicSourceReadsTheRealTarget) {
  Bench s(Boundary::kPeriodic);
  const CellId c = s.state.add_cell(1);
  s.state.copy_site(s.site(0, 7), c);
  s.fields.adhesion->at(0, 7) = 150.0;
  s.fields.stress->at(0, 7) = 5000.0;
  const auto yield = s.yield(kM2);
  EXPECT_DOUBLE_EQ(yield->yield_energy(s.copy(0, 7, -1, 0, kMediumCell, c), s.state), 2.4);
  EXPECT_DOUBLE_EQ(yield->yield_energy(s.copy(0, 7, -1, 1, kMediumCell, c), s.state), 2.4);
}

TEST(FocalAdhesionYield, EvaluationChangesNoState) {
  Bench s;
  s.fields.adhesion->at(5, 4) = 150.0;
  s.fields.stress->at(5, 4) = 5000.0;
  const auto yield = s.yield(kM2);
  const auto lattice = s.state.lattice().snapshot();
  const auto version = s.state.version();
  const auto adhesion = s.fields.adhesion->snapshot();
  const auto stress = s.fields.stress->snapshot();
  double sum = 0.0;
  for (CellId from : {kMediumCell, s.a, s.b}) {
    for (CellId into : {kMediumCell, s.a, s.b}) {
      sum += yield->yield_energy(s.copy(5, 4, 0, 1, from, into), s.state);
    }
  }
  EXPECT_DOUBLE_EQ(sum, 2 * 2.4);  // medium into a and into b (the field is per site)
  EXPECT_EQ(s.state.lattice().snapshot(), lattice);
  EXPECT_EQ(s.state.version(), version);
  EXPECT_EQ(s.fields.adhesion->snapshot(), adhesion);
  EXPECT_EQ(s.fields.stress->snapshot(), stress);
}

// Errors name their key (yield.<key>).
TEST(FocalAdhesionYield, FactoryErrors) {
  Bench s;
  auto error_key = [&](const std::string& body, FieldRegistry& fields) -> std::string {
    try {
      make_yield(body, s.state, fields);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(e.key()), std::string::npos) << e.what();
      return e.key();
    }
    return "(no error)";
  };
  FieldRegistry& fields = *s.fields.registry;
  EXPECT_EQ(error_key("", fields), "(no error)");
  EXPECT_EQ(error_key("adhesion_field = \"nothing\"", fields), "yield.adhesion_field");
  EXPECT_EQ(error_key("adhesion_field = \"strain\"", fields), "yield.adhesion_field");
  EXPECT_EQ(error_key("stress_field = \"nothing\"", fields), "yield.stress_field");
  EXPECT_EQ(error_key("stress_field = \"strain\"", fields), "yield.stress_field");
  // M1 does not read the stress: no stress field needed.
  EXPECT_EQ(error_key("reinforcement = 0\nstress_field = \"nothing\"", fields), "(no error)");
  // The original denominator needs N_h ≥ N₀ (D > 0); the thesis one does not.
  EXPECT_EQ(error_key("half_size = 40", fields), "yield.half_size");
  EXPECT_EQ(error_key("half_size = 40\ndenominator = \"thesis\"", fields), "(no error)");
  EXPECT_EQ(error_key("half_size = 50", fields), "(no error)");
  // Bounds and choices of the spec.
  EXPECT_EQ(error_key("reinforcement = 1.5", fields), "yield.reinforcement");
  EXPECT_EQ(error_key("reinforcement = -1", fields), "yield.reinforcement");
  EXPECT_EQ(error_key("lambda = -4", fields), "yield.lambda");
  EXPECT_EQ(error_key("stress_half = 0", fields), "yield.stress_half");
  EXPECT_EQ(error_key("denominator = \"other\"", fields), "yield.denominator");
  EXPECT_EQ(error_key("unknown_key = 1", fields), "yield.unknown_key");

  // No fields at all (no focal-adhesion phase, no substrate): the message names the field.
  FieldRegistry empty;
  const YieldFactory* factory = find_yield("focal_adhesion");
  const ParamValues values = validate_object(toml::parse(""), factory->spec, "test.toml", "yield");
  try {
    factory->make(values, TermContext{s.state.lattice(), s.state.cells(), empty});
    ADD_FAILURE() << "no error without an adhesion field";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "yield.adhesion_field");
    EXPECT_NE(std::string(e.what()).find("\"adhesion_size\""), std::string::npos) << e.what();
  }
  // Only the adhesion field: M2 needs the stress.
  empty.add<double>("adhesion_size", LatticeGeometry(s.state.lattice()));
  try {
    factory->make(values, TermContext{s.state.lattice(), s.state.cells(), empty});
    ADD_FAILURE() << "no error without a stress field";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "yield.stress_field");
    EXPECT_NE(std::string(e.what()).find("\"hydrostatic_stress\""), std::string::npos) << e.what();
  }

  // A field of another lattice.
  TestLatticeOptions other;
  other.width = 13;
  const CpmState elsewhere = make_random_state(other, 1);
  FieldRegistry mismatched;
  mismatched.add<double>("adhesion_size", LatticeGeometry(elsewhere.lattice()));
  EXPECT_EQ(error_key("reinforcement = 0", mismatched), "yield.adhesion_field");
}

TEST(FocalAdhesionYield, ConstructorChecks) {
  Bench s;
  const SiteField<double>& n = *s.fields.adhesion;
  FocalAdhesionYieldParams m2;  // p = 1
  EXPECT_THROW((void)FocalAdhesionYield(m2, n, nullptr), std::invalid_argument);
  EXPECT_NO_THROW((void)FocalAdhesionYield(m2, n, s.fields.stress));
  FocalAdhesionYieldParams m1;
  m1.reinforcement = 0.0;
  EXPECT_NO_THROW((void)FocalAdhesionYield(m1, n, nullptr));
  FocalAdhesionYieldParams bad = m1;
  bad.half_size = 10.0;
  EXPECT_THROW((void)FocalAdhesionYield(bad, n), std::invalid_argument);
  bad.denominator = YieldDenominator::kThesis;
  EXPECT_NO_THROW((void)FocalAdhesionYield(bad, n));
  bad = m1;
  bad.stress_half = 0.0;
  EXPECT_THROW((void)FocalAdhesionYield(bad, n), std::invalid_argument);
  bad = m1;
  bad.lambda = -1.0;
  EXPECT_THROW((void)FocalAdhesionYield(bad, n), std::invalid_argument);
  TestLatticeOptions other;
  other.width = 13;
  const CpmState elsewhere = make_random_state(other, 1);
  SiteField<double> wrong(LatticeGeometry(elsewhere.lattice()), 0.0);
  EXPECT_THROW((void)FocalAdhesionYield(m2, n, &wrong), std::invalid_argument);
}

// ---- Acceptance (eq. 4.1 with the corrected sign): exp(−(ΔH + Y)/T) ----

enum class CopyKind { kRetraction, kExtension, kCellCell };

// Vetoes every copy but one kind, so that the accepted fraction of the allowed copies measures
// that kind's acceptance alone.
class OnlyCopies final : public CopyConstraint {
 public:
  explicit OnlyCopies(CopyKind kind) : kind_(kind) {}
  std::string_view name() const override { return "only"; }
  bool allows(const CopyAttempt& a, const CpmState&) const override {
    switch (kind_) {
      case CopyKind::kRetraction:
        return a.target_cell != kMediumCell && a.source_cell == kMediumCell;
      case CopyKind::kExtension:
        return a.target_cell == kMediumCell && a.source_cell != kMediumCell;
      case CopyKind::kCellCell:
        return a.target_cell != kMediumCell && a.source_cell != kMediumCell;
    }
    return false;
  }

 private:
  CopyKind kind_;
};

// With N and g uniform, every allowed copy of a kind has the same ΔH + Y, so the acceptance is
// Bernoulli(min(1, exp(−(ΔH + Y)/T))) per copy. n ≥ 5e4 allowed copies give a binomial standard
// error sqrt(p(1−p)/n) ≤ 2.3e-3; the 5-sigma bound keeps false positives below 1e-6, while the
// yields tested shift p by ≥ 0.1. Every MCS restarts from the same configuration (retractions
// alone would empty the lattice). The ledger sums ΔH only: Y is dissipated, not part of H.
TEST(FocalAdhesionYield, AcceptanceMatchesBoltzmannWithTheYield) {
  struct Case {
    CopyKind kind;
    std::string body;
    double n, g, cost, temperature, yield;
  };
  const Case cases[] = {
      {CopyKind::kRetraction, kM1, 150.0, 5000.0, 0.5, 2.0, 1.6},
      {CopyKind::kRetraction, kM2, 150.0, 5000.0, 0.5, 2.0, 2.4},
      {CopyKind::kRetraction, kM1Thesis, 150.0, 0.0, -1.0, 1.0, 400.0 / 350.0},
      {CopyKind::kRetraction, kM2, 150.0, 5000.0, -3.0, 1.0, 2.4},  // ΔH + Y < 0: always
      {CopyKind::kRetraction, kM2, 50.0, 5000.0, 0.5, 2.0, 0.0},    // N = N₀: no yield
      {CopyKind::kExtension, kM2, 150.0, 5000.0, 0.5, 2.0, 0.0},
      {CopyKind::kCellCell, kM2, 150.0, 5000.0, 0.5, 2.0, 0.0},
  };
  TestLatticeOptions o;
  o.width = o.height = 60;
  o.cells = 120;
  const CpmState initial = make_random_state(o, 1);
  for (const Case& c : cases) {
    Fields fields(initial.lattice(), c.n, c.g);
    Hamiltonian h;
    h.add_term(std::make_unique<ConstantCostTerm>(c.cost));
    h.add_constraint(std::make_unique<OnlyCopies>(c.kind));
    h.set_yield(make_yield(c.body, initial, *fields.registry));
    PlainSampler sampler(initial.lattice(), Neighbourhood::of_order(2));
    SweepStatistics total;
    for (int mcs = 0; total.evaluated - total.vetoed < 50000; ++mcs) {
      ASSERT_LT(mcs, 20000) << "too few allowed copies";
      CpmState state = initial;
      RandomStream random(11, 1, static_cast<std::uint64_t>(mcs));
      total += sampler.sweep(state, h, c.temperature, random);
    }
    const auto allowed = static_cast<double>(total.evaluated - total.vetoed);
    const double expected = std::min(1.0, std::exp(-(c.cost + c.yield) / c.temperature));
    const double measured = static_cast<double>(total.accepted) / allowed;
    const double sigma = std::sqrt(expected * (1 - expected) / allowed);
    SCOPED_TRACE(c.body + " N " + std::to_string(c.n) + " cost " + std::to_string(c.cost));
    EXPECT_NEAR(measured, expected, 5 * sigma + 1e-12);
    EXPECT_NEAR(total.accepted_delta_energy, c.cost * static_cast<double>(total.accepted),
                1e-9 * static_cast<double>(total.accepted));
  }
}

}  // namespace
}  // namespace cellmatrix
