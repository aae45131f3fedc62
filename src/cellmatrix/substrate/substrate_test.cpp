#include "cellmatrix/substrate/substrate.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "cellmatrix/substrate/boundary_conditions.hpp"
#include "cellmatrix/substrate/solver_registry.hpp"
#include "cellmatrix/substrate/testing.hpp"

namespace cellmatrix {
namespace {

// A 12×10 plate under a uniaxial stretch of 100 Pa along y: a uniform stress field, so the
// hydrostatic stress is σ/2 = 50 Pa everywhere once it is computed.
struct CentredPlate : StretchedPlate {
  CentredPlate() : StretchedPlate(12, 10, 10000.0, 0.45, 100.0) {}
  double hydrostatic_at_centre() const { return fields.get<double>("hydrostatic_stress").at(6, 5); }
};

// Nobody reads the stresses: they are not computed (the strains are).
TEST(Substrate, StressesAreComputedOnlyWhenRead) {
  CentredPlate plate;
  plate.solve();
  EXPECT_FALSE(plate.substrate->stress_needed());
  EXPECT_EQ(plate.hydrostatic_at_centre(), 0.0);
  EXPECT_GT(plate.fields.get<Principal>("strain").at(6, 5).first, 0.0);
}

// A reader declared before the solve gets them from the first solve on; one that arrives
// after a solve (an output attached to a substrate solved once at build) gets them at once.
TEST(Substrate, AReaderBeforeOrAfterTheSolveSeesTheStresses) {
  CentredPlate before;
  (void)before.fields.read<double>("hydrostatic_stress");
  before.solve();
  EXPECT_TRUE(before.substrate->stress_needed());
  // 1e-6 relative: the direct solve of a uniform state is exact to rounding.
  EXPECT_NEAR(before.hydrostatic_at_centre(), 50.0, 50.0 * 1e-6);

  CentredPlate after;
  after.solve();
  EXPECT_EQ(after.hydrostatic_at_centre(), 0.0);
  (void)after.fields.read<SymTensor2>("stress");
  EXPECT_NEAR(after.hydrostatic_at_centre(), 50.0, 50.0 * 1e-6);
  EXPECT_NEAR(after.fields.get<SymTensor2>("stress").at(6, 5).yy, 100.0, 100.0 * 1e-6);
}

// E is stored once: the substrate's problem (and so every solver) reads the youngs_modulus
// field in place.
TEST(Substrate, TheProblemViewsTheModulusField) {
  CentredPlate plate;
  const SiteField<double>& field = plate.fields.get<double>("youngs_modulus");
  const ElementModuli& moduli = plate.substrate->problem().youngs_modulus;
  EXPECT_FALSE(moduli.owns_values());
  EXPECT_EQ(moduli.row(0), &field.at(0, 0));
  EXPECT_EQ(moduli.row(3), &field.at(0, 3));
  EXPECT_EQ(moduli(11, 9), 10000.0);
}

// An owning ElementModuli copies its values; a view's copy views the same values.
TEST(ElementModuli, CopiesOwnOrViewAsTheOriginal) {
  ElementModuli owned(3, 2, 5.0);
  ElementModuli copy = owned;
  copy.set(1, 1, 7.0);
  EXPECT_EQ(owned(1, 1), 5.0);
  EXPECT_EQ(copy(1, 1), 7.0);
  EXPECT_NE(copy.row(0), owned.row(0));
  const ElementModuli view = ElementModuli::view(owned.row(0), 3, 3, 2);
  const ElementModuli view_copy = view;  // NOLINT(performance-unnecessary-copy-initialization)
  EXPECT_EQ(view_copy.row(1), owned.row(1));
  EXPECT_THROW(ElementModuli(view).set(0, 0, 1.0), std::logic_error);
  ElementModuli moved = std::move(copy);
  EXPECT_EQ(moved(1, 1), 7.0);
}

}  // namespace
}  // namespace cellmatrix

namespace cellmatrix {
namespace {

// The substrate's stresses are its material's: each element's σ = D(E(i, j), ν) ε for the
// linear isotropic material (eq. 2.6), exactly; with a uniform stress modulus (the original
// code on gradients) the stresses use that E instead, while the solve keeps each element's E.
TEST(Material, SubstrateStressesAreTheMaterialsAndTheUniformModulusReplacesE) {
  CentredPlate plate;
  const Material& material = plate.substrate->material();
  EXPECT_EQ(material.name(), "linear_isotropic");
  EXPECT_EQ(material.moduli().row(0), &plate.fields.get<double>("youngs_modulus").at(0, 0));
  (void)plate.fields.read<SymTensor2>("stress");
  plate.solve();
  const SymTensor2 strain = plate.fields.get<SymTensor2>("strain_tensor").at(4, 3);
  const SymTensor2 expected = plane_stress(strain, 10000.0, 0.45);
  const SymTensor2 stress = plate.fields.get<SymTensor2>("stress").at(4, 3);
  EXPECT_EQ(stress.xx, expected.xx);
  EXPECT_EQ(stress.yy, expected.yy);
  EXPECT_EQ(stress.xy, expected.xy);
  plate.substrate->set_uniform_stress_modulus(20000.0);
  EXPECT_NE(&plate.substrate->stress_material(), &material);
  plate.substrate->update_fields();
  EXPECT_EQ(plate.fields.get<SymTensor2>("stress").at(4, 3).yy,
            plane_stress(strain, 20000.0, 0.45).yy);
  plate.substrate->set_uniform_stress_modulus(0.0);
  EXPECT_EQ(&plate.substrate->stress_material(), &material);
}

}  // namespace
}  // namespace cellmatrix
