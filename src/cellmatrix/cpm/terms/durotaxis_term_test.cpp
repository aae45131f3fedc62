// The durotaxis term (eq. 2.8, 2.9, 3.2) by hand: strain states, copy directions, the
// extension / retraction / cell–cell indicator, both site rules, the retraction factor, every
// h(E), both stiffening modes, per-site moduli, the factory's errors, and that the term is
// directional (no H; see durotaxis_term.hpp and kDirectionalTerms in energy_term_test.cpp).
#include "cellmatrix/cpm/terms/durotaxis_term.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "cellmatrix/core/validate.hpp"
#include "cellmatrix/cpm/hamiltonian.hpp"
#include "cellmatrix/cpm/terms/register_terms.hpp"
#include "cellmatrix/cpm/testing.hpp"

namespace cellmatrix {
namespace {

using testing::copy_attempt;
using testing::empty_strip;
using testing::make_random_state;

constexpr double kE0 = 12e3;  // Pa
const double kHalf = std::sqrt(0.5);

// Default response: sigmoid with E_θ = 15 kPa, β = 0.5 /kPa.
double sigmoid(double e) {
  return 1.0 / (1.0 + std::exp(-0.5e-3 * (e - 15e3)));
}

// A 12×10 lattice with a kind-1 cell `a` at (4,4) and a kind-2 cell `b` at (5,4), a zero
// "strain" field and a "modulus" field of 12 kPa everywhere.
struct Bench {
  CpmState state;
  std::unique_ptr<FieldRegistry> fields = std::make_unique<FieldRegistry>();
  SiteField<Principal>* strain = nullptr;
  SiteField<double>* modulus = nullptr;
  CellId a = 0;
  CellId b = 0;

  explicit Bench(Boundary boundary_x = Boundary::kWall)
      : state(make_random_state(empty_strip(boundary_x), 1)) {
    const LatticeGeometry geometry(state.lattice());
    strain = &fields->add<Principal>("strain", geometry);
    modulus = &fields->add<double>("modulus", geometry, kE0);
    a = state.add_cell(1);
    b = state.add_cell(2);
    state.copy_site(site(4, 4), a);
    state.copy_site(site(5, 4), b);
  }
  SiteIndex site(int x, int y) const { return state.lattice().index(x, y); }

  // σ(source) = from is copied into target (tx, ty); source = target + (dx, dy).
  CopyAttempt copy(int tx, int ty, int dx, int dy, CellId from, CellId into) const {
    return copy_attempt(state.lattice(), tx, ty, dx, dy, from, into);
  }

  // The bias an [energy.durotaxis] table builds (durotaxis makes no energy term).
  std::unique_ptr<CopyBias> term(const std::string& body) const {
    const EnergyTermFactory* factory = find_energy_term("durotaxis");
    if (factory == nullptr) throw std::logic_error("durotaxis is not registered");
    const ParamValues values =
        validate_object(toml::parse(body), factory->spec, "test.toml", "energy.durotaxis");
    HamiltonianParts parts =
        factory->make(values, TermContext{state.lattice(), state.cells(), *fields});
    if (parts.term) throw std::logic_error("durotaxis built an energy term");
    return std::move(parts.bias);
  }
  double delta(const std::string& body, const CopyAttempt& attempt) const {
    return term(body)->bias(attempt, state);
  }
};

const std::string kBasic = "lambda = 10\nperceived_modulus = 12000";

TEST(Durotaxis, IsRegisteredWithEveryParameter) {
  const EnergyTermFactory* factory = find_energy_term("durotaxis");
  ASSERT_NE(factory, nullptr);
  for (const char* key :
       {"lambda", "strain_field", "perceived_modulus", "modulus_field", "stiffening",
        "stiffening_strain", "response", "threshold", "steepness", "saturation", "peak", "width",
        "site_rule", "retraction_factor", "cell_cell"}) {
    bool found = false;
    for (const ParamSpec& p : factory->spec.params) found = found || p.key == key;
    EXPECT_TRUE(found) << key;
  }
}

// Pure stretch along x at the target: ε₁ = 0.1 along (1, 0), ε₂ = −0.045 (compression does not
// stiffen): h₁ = h(E₀(1 + 0.1/0.1)) = h(24 kPa), h₂ = h(12 kPa).
TEST(Durotaxis, StretchAlongXByHand) {
  Bench s;
  s.strain->at(6, 4) = Principal{0.1, -0.045, 1.0, 0.0};
  const double h1 = sigmoid(24e3);
  const double h2 = sigmoid(12e3);
  // ΔH reads only the attempt (cells, direction, sites), the kinds and the fields.
  EXPECT_NEAR(s.delta(kBasic, s.copy(6, 4, -1, 0, s.a, kMediumCell)), -10.0 * h1, 1e-12);
  EXPECT_NEAR(s.delta(kBasic, s.copy(6, 4, 1, 0, s.a, kMediumCell)), -10.0 * h1, 1e-12);
  EXPECT_NEAR(s.delta(kBasic, s.copy(6, 4, 0, 1, s.a, kMediumCell)), -10.0 * h2, 1e-12);
  EXPECT_NEAR(s.delta(kBasic, s.copy(6, 4, 0, -1, s.a, kMediumCell)), -10.0 * h2, 1e-12);
  EXPECT_NEAR(s.delta(kBasic, s.copy(6, 4, 1, 1, s.a, kMediumCell)), -10.0 * 0.5 * (h1 + h2),
              1e-12);
  EXPECT_NEAR(s.delta(kBasic, s.copy(6, 4, -1, 1, s.a, kMediumCell)), -10.0 * 0.5 * (h1 + h2),
              1e-12);
  // A copy two sites away (stencils beyond Moore): v_m is normalised, (2, 1)/√5.
  EXPECT_NEAR(s.delta(kBasic, s.copy(6, 4, 2, 1, s.a, kMediumCell)), -10.0 * (0.8 * h1 + 0.2 * h2),
              1e-12);
}

// Stretch along 45°: v₁ = (1, 1)/√2, v₂ = (−1, 1)/√2.
TEST(Durotaxis, StretchAlongDiagonalByHand) {
  Bench s;
  s.strain->at(6, 4) = Principal{0.05, 0.0, kHalf, kHalf};
  const double h1 = sigmoid(18e3);
  const double h2 = sigmoid(12e3);
  EXPECT_NEAR(s.delta(kBasic, s.copy(6, 4, 1, 1, s.a, kMediumCell)), -10.0 * h1, 1e-12);
  EXPECT_NEAR(s.delta(kBasic, s.copy(6, 4, -1, -1, s.a, kMediumCell)), -10.0 * h1, 1e-12);
  EXPECT_NEAR(s.delta(kBasic, s.copy(6, 4, 1, -1, s.a, kMediumCell)), -10.0 * h2, 1e-12);
  EXPECT_NEAR(s.delta(kBasic, s.copy(6, 4, 1, 0, s.a, kMediumCell)), -10.0 * 0.5 * (h1 + h2),
              1e-12);
  EXPECT_NEAR(s.delta(kBasic, s.copy(6, 4, 0, -1, s.a, kMediumCell)), -10.0 * 0.5 * (h1 + h2),
              1e-12);
}

// Pure compression along x: ε₁ = 0 along (0, 1), ε₂ = −0.1 along (−1, 0). Stretch stiffening
// only: E = E₀ in every direction; with compression stiffening the x direction perceives 2E₀.
TEST(Durotaxis, CompressionByHandInBothStiffeningModes) {
  Bench s;
  s.strain->at(6, 4) = Principal{0.0, -0.1, 0.0, 1.0};
  const std::string stretch = kBasic;
  const std::string both = kBasic + "\nstiffening = \"stretch_and_compression\"";
  for (const Offset d : {Offset{1, 0}, Offset{0, 1}, Offset{1, 1}}) {
    EXPECT_NEAR(s.delta(stretch, s.copy(6, 4, d.dx, d.dy, s.a, kMediumCell)), -10.0 * sigmoid(12e3),
                1e-12);
  }
  EXPECT_NEAR(s.delta(both, s.copy(6, 4, 1, 0, s.a, kMediumCell)), -10.0 * sigmoid(24e3), 1e-12);
  EXPECT_NEAR(s.delta(both, s.copy(6, 4, 0, 1, s.a, kMediumCell)), -10.0 * sigmoid(12e3), 1e-12);
  EXPECT_NEAR(s.delta(both, s.copy(6, 4, 1, 1, s.a, kMediumCell)),
              -10.0 * 0.5 * (sigmoid(24e3) + sigmoid(12e3)), 1e-12);
}

TEST(Durotaxis, PerceivedModulusOfEquation2_9) {
  Bench s;
  const auto stretch = s.term(kBasic);
  const auto both = s.term(kBasic +
                           "\nstiffening = \"stretch_and_compression\"\n"
                           "stiffening_strain = 0.2");
  const auto& t1 = dynamic_cast<const DurotaxisBias&>(*stretch);
  const auto& t2 = dynamic_cast<const DurotaxisBias&>(*both);
  EXPECT_DOUBLE_EQ(t1.perceived_modulus(0.05, kE0), kE0 * 1.5);
  EXPECT_DOUBLE_EQ(t1.perceived_modulus(0.0, kE0), kE0);
  EXPECT_DOUBLE_EQ(t1.perceived_modulus(-0.05, kE0), kE0);
  EXPECT_DOUBLE_EQ(t2.perceived_modulus(0.05, kE0), kE0 * 1.25);
  EXPECT_DOUBLE_EQ(t2.perceived_modulus(0.0, kE0), kE0);
  EXPECT_DOUBLE_EQ(t2.perceived_modulus(-0.05, kE0), kE0 * 1.25);
}

// Equal principal strains: no preferred direction.
TEST(Durotaxis, IsotropicStrainHasNoDirection) {
  Bench s;
  s.strain->at(6, 4) = Principal{0.03, 0.03, 0.6, 0.8};
  const auto term = s.term(kBasic);
  const double axis = term->bias(s.copy(6, 4, 1, 0, s.a, kMediumCell), s.state);
  EXPECT_NEAR(axis, -10.0 * sigmoid(kE0 * 1.3), 1e-12);
  const Neighbourhood order3 = Neighbourhood::of_order(3);
  for (const Offset d : order3.offsets()) {
    EXPECT_NEAR(term->bias(s.copy(6, 4, d.dx, d.dy, s.a, kMediumCell), s.state), axis, 1e-12);
  }
}

// g: +1 extension, −1 retraction, 0 at cell–cell copies ("cancel"), both parts ("both");
// medium–medium never reaches a term but gives 0.
TEST(Durotaxis, ExtensionRetractionCellCellIndicator) {
  Bench s;
  s.strain->at(6, 4) = Principal{0.1, 0.0, 1.0, 0.0};
  const double d = sigmoid(24e3);  // copies along x
  const std::string per_kind = "lambda = { kind1 = 10, kind2 = 4 }\nperceived_modulus = 12000";
  EXPECT_NEAR(s.delta(per_kind, s.copy(6, 4, -1, 0, s.a, kMediumCell)), -10.0 * d, 1e-12);
  EXPECT_NEAR(s.delta(per_kind, s.copy(6, 4, -1, 0, s.b, kMediumCell)), -4.0 * d, 1e-12);
  EXPECT_NEAR(s.delta(per_kind, s.copy(6, 4, -1, 0, kMediumCell, s.a)), 10.0 * d, 1e-12);
  EXPECT_NEAR(s.delta(per_kind, s.copy(6, 4, -1, 0, kMediumCell, s.b)), 4.0 * d, 1e-12);
  EXPECT_EQ(s.delta(per_kind, s.copy(6, 4, -1, 0, s.a, s.b)), 0.0);
  EXPECT_EQ(s.delta(per_kind, s.copy(6, 4, -1, 0, kMediumCell, kMediumCell)), 0.0);
  // "both": a gains (−10·d), b loses (+4·d); with equal λ and k = 1 it cancels exactly.
  const std::string both = per_kind + "\ncell_cell = \"both\"";
  EXPECT_NEAR(s.delta(both, s.copy(6, 4, -1, 0, s.a, s.b)), -6.0 * d, 1e-12);
  EXPECT_NEAR(s.delta(both, s.copy(6, 4, -1, 0, s.b, s.a)), 6.0 * d, 1e-12);
  EXPECT_EQ(s.delta(kBasic + "\ncell_cell = \"both\"", s.copy(6, 4, -1, 0, s.a, s.b)), 0.0);
  EXPECT_EQ(s.delta(both, s.copy(6, 4, -1, 0, kMediumCell, kMediumCell)), 0.0);
}

// Different strains at source (5,4) and target (6,4).
TEST(Durotaxis, SiteRules) {
  Bench s;
  s.strain->at(6, 4) = Principal{0.1, 0.0, 1.0, 0.0};   // target: h along x = h(24 kPa)
  s.strain->at(5, 4) = Principal{0.05, 0.0, 1.0, 0.0};  // source: h along x = h(18 kPa)
  const double at_target = sigmoid(24e3);
  const double at_source = sigmoid(18e3);
  const std::string target = kBasic;
  const std::string source = kBasic + "\nsite_rule = \"target_extension_source_retraction\"";
  const CopyAttempt extension = s.copy(6, 4, -1, 0, s.a, kMediumCell);
  const CopyAttempt retraction = s.copy(6, 4, -1, 0, kMediumCell, s.a);
  EXPECT_NEAR(s.delta(target, extension), -10.0 * at_target, 1e-12);
  EXPECT_NEAR(s.delta(source, extension), -10.0 * at_target, 1e-12);
  EXPECT_NEAR(s.delta(target, retraction), 10.0 * at_target, 1e-12);
  EXPECT_NEAR(s.delta(source, retraction), 10.0 * at_source, 1e-12);
  // Cell–cell with "both" under the ch. 2 rule does not cancel: −λD(x′) + λD(x).
  EXPECT_NEAR(s.delta(source + "\ncell_cell = \"both\"", s.copy(6, 4, -1, 0, s.a, s.b)),
              -10.0 * at_target + 10.0 * at_source, 1e-12);
  EXPECT_EQ(s.delta(source, s.copy(6, 4, -1, 0, s.a, s.b)), 0.0);
}

// On a periodic axis the source may be a halo index: its strain is that of the real site.
TEST(Durotaxis, SourceRuleReadsTheRealSiteOfAHaloSource) {
  Bench s(Boundary::kPeriodic);
  s.strain->at(11, 4) = Principal{0.05, 0.0, 1.0, 0.0};  // the image of (−1, 4)
  const CopyAttempt retraction = s.copy(0, 4, -1, 0, kMediumCell, s.a);
  ASSERT_FALSE(s.state.lattice().is_real(retraction.source));
  EXPECT_NEAR(s.delta(kBasic + "\nsite_rule = \"target_extension_source_retraction\"", retraction),
              10.0 * sigmoid(18e3), 1e-12);
  EXPECT_NEAR(s.delta(kBasic, retraction), 10.0 * sigmoid(12e3), 1e-12);  // target (0,4)
}

TEST(Durotaxis, RetractionFactorScalesRetractionsOnly) {
  Bench s;
  s.strain->at(6, 4) = Principal{0.1, -0.02, kHalf, kHalf};
  const CopyAttempt extension = s.copy(6, 4, 1, 0, s.a, kMediumCell);
  const CopyAttempt retraction = s.copy(6, 4, 1, 0, kMediumCell, s.a);
  const double d = 0.5 * (sigmoid(24e3) + sigmoid(12e3));
  for (double k : {0.5, 1.0, 2.0}) {
    const std::string body = kBasic + "\nretraction_factor = " + std::to_string(k);
    EXPECT_NEAR(s.delta(body, extension), -10.0 * d, 1e-12) << k;
    EXPECT_NEAR(s.delta(body, retraction), k * 10.0 * d, 1e-12) << k;
    EXPECT_NEAR(s.delta(body + "\ncell_cell = \"both\"", s.copy(6, 4, 1, 0, s.a, s.b)),
                (k - 1.0) * 10.0 * d, 1e-12)
        << k;
  }
}

// Every h(E) against its formula (fig. 2.11), parameters given in kPa.
TEST(Durotaxis, ResponseFunctions) {
  Bench s;
  auto response = [&](const std::string& extra, double e) {
    const auto term = s.term(kBasic + "\n" + extra);
    return dynamic_cast<const DurotaxisBias&>(*term).response(e);
  };
  for (double e : {0.0, 5e3, 15e3, 17e3, 30e3, 45e3}) {
    SCOPED_TRACE(e);
    EXPECT_NEAR(response("", e), sigmoid(e), 1e-14);
    EXPECT_NEAR(response("threshold = 20\nsteepness = 0.3", e),
                1.0 / (1.0 + std::exp(-0.3e-3 * (e - 20e3))), 1e-14);
    EXPECT_NEAR(response("response = \"saturating\"", e), (e / 15e3) / (1.0 + e / 15e3), 1e-14);
    EXPECT_NEAR(response("response = \"linear\"", e), std::min(e / 30e3, 1.0), 1e-14);
    EXPECT_NEAR(response("response = \"linear\"\nsaturation = 10", e), std::min(e / 10e3, 1.0),
                1e-14);
    EXPECT_NEAR(response("response = \"gaussian\"", e),
                std::exp(-(e - 15e3) * (e - 15e3) / (2.0 * 2e3 * 2e3)), 1e-14);
    EXPECT_NEAR(response("response = \"gaussian\"\npeak = 10\nwidth = 5", e),
                std::exp(-(e - 10e3) * (e - 10e3) / (2.0 * 5e3 * 5e3)), 1e-14);
    const double x = 0.5e-3 * (e - 15e3);
    EXPECT_NEAR(response("response = \"sqrt_sigmoid\"", e),
                0.5 * (1.0 + x / std::sqrt(1.0 + x * x)), 1e-14);
  }
  // Landmarks: half response at the threshold, the saturating form at E_θ, the Gaussian peak.
  EXPECT_DOUBLE_EQ(response("", 15e3), 0.5);
  EXPECT_DOUBLE_EQ(response("response = \"sqrt_sigmoid\"", 15e3), 0.5);
  EXPECT_DOUBLE_EQ(response("response = \"saturating\"", 15e3), 0.5);
  EXPECT_DOUBLE_EQ(response("response = \"gaussian\"", 15e3), 1.0);
  EXPECT_DOUBLE_EQ(response("response = \"linear\"", 60e3), 1.0);
  // And through ΔH: linear response, stretch along x, λ = 20 (fig. 2.11C).
  s.strain->at(6, 4) = Principal{0.05, 0.0, 1.0, 0.0};
  EXPECT_NEAR(s.delta("lambda = 20\nperceived_modulus = 12000\nresponse = \"linear\"",
                      s.copy(6, 4, 1, 0, s.a, kMediumCell)),
              -20.0 * 18e3 / 30e3, 1e-12);
}

// A per-site modulus: the E₀ under the site used, not a scalar.
TEST(Durotaxis, ModulusField) {
  Bench s;
  s.strain->at(6, 4) = Principal{0.1, 0.0, 1.0, 0.0};
  s.strain->at(5, 4) = Principal{0.1, 0.0, 1.0, 0.0};
  s.modulus->at(6, 4) = 5e3;
  s.modulus->at(5, 4) = 20e3;
  const std::string body = "lambda = 10\nmodulus_field = \"modulus\"";
  EXPECT_NEAR(s.delta(body, s.copy(6, 4, 1, 0, s.a, kMediumCell)), -10.0 * sigmoid(10e3), 1e-12);
  EXPECT_NEAR(s.delta(body, s.copy(6, 4, 0, 1, s.a, kMediumCell)), -10.0 * sigmoid(5e3), 1e-12);
  EXPECT_NEAR(s.delta(body + "\nsite_rule = \"target_extension_source_retraction\"",
                      s.copy(6, 4, -1, 0, kMediumCell, s.a)),
              10.0 * sigmoid(40e3), 1e-12);
  // The field is read at evaluation time: the substrate may rewrite it every MCS.
  const auto term = s.term(body);
  s.modulus->at(6, 4) = 30e3;
  EXPECT_NEAR(term->bias(s.copy(6, 4, 0, 1, s.a, kMediumCell), s.state), -10.0 * sigmoid(30e3),
              1e-12);
}

TEST(Durotaxis, ReadsTheStrainFieldLive) {
  Bench s;
  const auto term = s.term(kBasic);
  const CopyAttempt attempt = s.copy(6, 4, 1, 0, s.a, kMediumCell);
  EXPECT_NEAR(term->bias(attempt, s.state), -10.0 * sigmoid(12e3), 1e-12);
  s.strain->at(6, 4) = Principal{0.1, 0.0, 1.0, 0.0};
  EXPECT_NEAR(term->bias(attempt, s.state), -10.0 * sigmoid(24e3), 1e-12);
}

// Errors name their key.
TEST(Durotaxis, FactoryErrors) {
  Bench s;
  auto error_key = [&](const std::string& body) -> std::string {
    try {
      s.term(body);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(e.key()), std::string::npos) << e.what();
      return e.key();
    }
    return "(no error)";
  };
  EXPECT_EQ(error_key(kBasic + "\nstrain_field = \"nothing\""), "energy.durotaxis.strain_field");
  EXPECT_EQ(error_key(kBasic + "\nstrain_field = \"modulus\""), "energy.durotaxis.strain_field");
  // Without an explicit E₀ the substrate's "youngs_modulus" field is required (absent here).
  EXPECT_EQ(error_key("lambda = 10"), "energy.durotaxis.modulus_field");
  EXPECT_EQ(error_key("lambda = 10\nmodulus_field = \"\""), "energy.durotaxis.perceived_modulus");
  // An explicit E₀ wins over a field.
  EXPECT_EQ(error_key(kBasic + "\nmodulus_field = \"modulus\""), "(no error)");
  EXPECT_EQ(error_key("lambda = 10\nmodulus_field = \"nothing\""),
            "energy.durotaxis.modulus_field");
  EXPECT_EQ(error_key("lambda = 10\nmodulus_field = \"strain\""), "energy.durotaxis.modulus_field");
  EXPECT_EQ(error_key("lambda = { kind1 = 3 }\nperceived_modulus = 12000"),
            "energy.durotaxis.lambda");
  // The old name of perceived_modulus is refused with the new one.
  try {
    s.term("lambda = 10\nyoungs_modulus = 12000");
    ADD_FAILURE() << "the old key was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'energy.durotaxis.youngs_modulus' (renamed "
                                         "'energy.durotaxis.perceived_modulus')"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(s.term(kBasic + "\nresponse = \"cubic\""), InputError);
  EXPECT_THROW(s.term(kBasic + "\nwidth = 0"), InputError);

  // Without a "strain" field at all (no substrate configured).
  FieldRegistry empty;
  const EnergyTermFactory* factory = find_energy_term("durotaxis");
  const ParamValues values =
      validate_object(toml::parse(kBasic), factory->spec, "test.toml", "energy.durotaxis");
  try {
    factory->make(values, TermContext{s.state.lattice(), s.state.cells(), empty});
    ADD_FAILURE() << "no error without a strain field";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "energy.durotaxis.strain_field");
    EXPECT_NE(std::string(e.what()).find("\"strain\""), std::string::npos) << e.what();
  }
}

TEST(Durotaxis, EvaluationChangesNoState) {
  Bench s;
  s.strain->at(6, 4) = Principal{0.1, -0.03, kHalf, kHalf};
  const auto term = s.term(kBasic +
                           "\ncell_cell = \"both\"\n"
                           "site_rule = \"target_extension_source_retraction\"");
  const auto lattice = s.state.lattice().snapshot();
  const auto version = s.state.version();
  const auto strain = s.strain->snapshot();
  const auto modulus = s.modulus->snapshot();
  double sum = 0.0;
  for (CellId from : {kMediumCell, s.a, s.b}) {
    for (CellId into : {kMediumCell, s.a, s.b}) {
      sum += term->bias(s.copy(6, 4, -1, 1, from, into), s.state);
    }
  }
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_EQ(s.state.lattice().snapshot(), lattice);
  EXPECT_EQ(s.state.version(), version);
  const auto strain_after = s.strain->snapshot();
  ASSERT_EQ(strain_after.size(), strain.size());
  for (std::size_t i = 0; i < strain.size(); ++i) {
    EXPECT_EQ(strain_after[i].first, strain[i].first);
    EXPECT_EQ(strain_after[i].cos, strain[i].cos);
  }
  EXPECT_EQ(s.modulus->snapshot(), modulus);
}

// The documented energy bookkeeping: durotaxis is a copy bias, in the cost the sampler accepts
// on but in no H and no ΔH: total_energy(), the breakdown and delta_energy() hold the adhesion
// term alone, so the ledger of accepted ΔH stays H(end) − H(start), and the bias is reported
// apart (durotaxis_term.hpp).
TEST(Durotaxis, IsInTheCopyCostButNotInTheEnergyLedger) {
  Bench s;
  s.strain->at(6, 4) = Principal{0.1, 0.0, 1.0, 0.0};
  Hamiltonian with;
  Hamiltonian without;
  const std::string adhesion =
      R"(J = { "kind1:medium" = 1.25, "kind2:medium" = 1.25, "kind1:kind1" = 2.5,"kind1:kind2" = 2.5, "kind2:kind2" = 2.5 })";
  const EnergyTermFactory* adhesion_factory = find_energy_term("adhesion");
  const auto adhesion_term = [&] {
    return adhesion_factory->make(
        validate_object(toml::parse(adhesion), adhesion_factory->spec, "t", "energy.adhesion"),
        TermContext{s.state.lattice(), s.state.cells(), *s.fields});
  };
  with.add(adhesion_term());
  with.add_bias(s.term(kBasic));
  without.add(adhesion_term());

  const CopyAttempt attempt = s.copy(6, 4, -1, 0, s.b, kMediumCell);
  const double duro = -10.0 * sigmoid(24e3);
  const double delta = without.delta_energy(attempt, s.state);
  const CopyCost cost = with.copy_cost(attempt, s.state);
  EXPECT_EQ(cost.delta_energy, delta);
  EXPECT_NEAR(cost.bias, duro, 1e-12);
  EXPECT_EQ(cost.total, delta + cost.bias);  // the acceptance's sum, in the order added
  EXPECT_EQ(with.delta_energy(attempt, s.state), delta);
  EXPECT_DOUBLE_EQ(with.total_energy(s.state), without.total_energy(s.state));
  const auto breakdown = with.energy_breakdown(s.state);
  ASSERT_EQ(breakdown.size(), 1u);
  EXPECT_EQ(breakdown[0].first, "adhesion");

  const double before = with.total_energy(s.state);
  s.state.copy_site(attempt.target, attempt.source_cell);
  EXPECT_NEAR(cost.delta_energy, with.total_energy(s.state) - before, 1e-12);
}

TEST(Durotaxis, ConstructorRejectsBadParameters) {
  Bench s;
  DurotaxisParams p;
  p.lambda = {0.0, 10.0, 10.0};
  EXPECT_THROW(DurotaxisBias(p, *s.strain), std::invalid_argument);  // no E₀, no field
  p.perceived_modulus = kE0;
  EXPECT_NO_THROW(DurotaxisBias(p, *s.strain));
  DurotaxisParams with_field;
  with_field.lambda = {0.0, 1.0, 1.0};
  EXPECT_NO_THROW(DurotaxisBias(with_field, *s.strain, s.modulus));  // E₀ from the field
  p.stiffening_strain = 0.0;
  EXPECT_THROW(DurotaxisBias(p, *s.strain), std::invalid_argument);
  p.stiffening_strain = 0.1;
  p.width = 0.0;
  EXPECT_THROW(DurotaxisBias(p, *s.strain), std::invalid_argument);
}

}  // namespace
}  // namespace cellmatrix
