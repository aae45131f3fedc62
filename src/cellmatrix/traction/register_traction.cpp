#include "cellmatrix/traction/register_traction.hpp"

#include "cellmatrix/traction/centroid_traction.hpp"
#include "cellmatrix/traction/fma_traction.hpp"
#include "cellmatrix/traction/hamiltonian_traction.hpp"

namespace cellmatrix {
namespace {

ParamSpec traction_spec() {
  return {"traction",
          ParamType::kReal,
          "nN/µm",
          0.0,
          1e6,  // 10⁸ × the thesis's 0.01; 1e308 made the load inf
          "0.01",
          "μ, cell tension per unit length (1 nN/µm = 1e-3 N/m; ch. 2: 0.01, ch. 3: 0.0025)",
          {}};
}

ParamSpec thickness_spec() {
  return {"thickness",
          ParamType::kReal,
          "µm",
          1e-6,
          std::nullopt,
          "10",
          "t, substrate thickness; the force per node is μ/t·Σ(x_j − x_i) (ch. 4 original: 1)",
          {}};
}

void require_walled(const ParamValues& v, const TractionContext& ctx) {
  if (ctx.lattice.boundary_x() == Boundary::kPeriodic ||
      ctx.lattice.boundary_y() == Boundary::kPeriodic) {
    throw v.error("type", "traction needs a walled lattice (the substrate mesh does not wrap)");
  }
}

std::vector<TractionFactory> build_registry() {
  std::vector<TractionFactory> registry;

  registry.push_back(
      {{"fma",
        "first-moment-of-area traction F_i = μ/t·Σ_j (x_j − x_i) over the cell's nodes, "
        "with line of sight (eq. 3.6, 3.10) or all pairs (eq. 2.7), optionally /area (eq. 4.9)",
        {traction_spec(),
         thickness_spec(),
         {"line_of_sight",
          ParamType::kBoolean,
          "",
          std::nullopt,
          std::nullopt,
          "true",
          "count a pair only if the segment between the nodes stays inside the cell (ch. 3, 4); "
          "false: all pairs (ch. 2)",
          {}},
         {"divide_by_area",
          ParamType::kBoolean,
          "",
          std::nullopt,
          std::nullopt,
          "false",
          "divide the force by the cell area in sites (ch. 4, eq. 4.9)",
          {}}}},
       [](const ParamValues& v, const TractionContext& ctx) -> std::unique_ptr<TractionModel> {
         require_walled(v, ctx);
         FmaParams p;
         p.traction = v.real("traction") * kNewtonPerMetrePerNanonewtonPerMicrometre;
         p.thickness_m = v.real("thickness") * kMetrePerMicrometre;
         p.spacing_m = ctx.spacing_m;
         p.line_of_sight = v.boolean("line_of_sight");
         p.divide_by_area = v.boolean("divide_by_area");
         return std::make_unique<FmaTraction>(p);
       }});

  registry.push_back(
      {{"centroid",
        "centroid pull F_i = μ/t·n_c·(X_c − x_i) towards the cell centre (van Oers et al. 2014, "
        "fig. 3.7A; = eq. 2.7 for center = \"nodes\")",
        {traction_spec(),
         thickness_spec(),
         {"center",
          ParamType::kChoice,
          "",
          std::nullopt,
          std::nullopt,
          "\"nodes\"",
          "X_c: mean of the cell's nodes (balanced, = eq. 2.7) or centre of mass of its sites",
          {"nodes", "sites"}}}},
       [](const ParamValues& v, const TractionContext& ctx) -> std::unique_ptr<TractionModel> {
         require_walled(v, ctx);
         CentroidParams p;
         p.traction = v.real("traction") * kNewtonPerMetrePerNanonewtonPerMicrometre;
         p.thickness_m = v.real("thickness") * kMetrePerMicrometre;
         p.spacing_m = ctx.spacing_m;
         p.center =
             v.text("center") == "sites" ? CentroidKind::kSiteCentroid : CentroidKind::kNodeMean;
         return std::make_unique<CentroidTraction>(p);
       }});

  registry.push_back(
      {{"hamiltonian",
        "forces from the Hamiltonian by virtual work: ΔĤ in N, NE, E, SE (eq. 7.3), projected "
        "to nodes (eq. 7.4–7.7), least-squares fit per node (eq. 7.12)",
        {{"force_scale",
          ParamType::kReal,
          "N/m",
          0.0,
          std::nullopt,
          "",
          "nodal load per unit of f (CPM energy per lattice spacing): energy unit / (Δx·t)",
          {}},
         {"axis_weight",
          ParamType::kChoice,
          "",
          std::nullopt,
          std::nullopt,
          "\"thesis\"",
          "weight of each of the two N/E edges at a node: ¼ as printed (eq. 7.4, 7.6) or ½",
          {"thesis", "mean"}}}},
       [](const ParamValues& v, const TractionContext& ctx) -> std::unique_ptr<TractionModel> {
         require_walled(v, ctx);
         if (ctx.hamiltonian == nullptr) {
           throw v.error("type", "hamiltonian traction needs the simulation's Hamiltonian");
         }
         HamiltonianTractionParams p;
         p.force_scale = v.real("force_scale");
         p.axis_weight = v.text("axis_weight") == "mean" ? AxisWeight::kMean : AxisWeight::kThesis;
         return std::make_unique<HamiltonianTraction>(p, *ctx.hamiltonian);
       }});
  return registry;
}

}  // namespace

const std::vector<TractionFactory>& traction_registry() {
  static const std::vector<TractionFactory> registry = build_registry();
  return registry;
}

const TractionFactory* find_traction(const std::string& type) {
  for (const TractionFactory& f : traction_registry()) {
    if (f.spec.type == type) return &f;
  }
  return nullptr;
}

}  // namespace cellmatrix
