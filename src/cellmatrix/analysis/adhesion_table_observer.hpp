// adhesions.csv: the focal-adhesion summary per cell per sampled MCS (thesis ch. 4).
#pragma once

#include <filesystem>

#include "cellmatrix/adhesions/focal_adhesion_model.hpp"
#include "cellmatrix/analysis/observer.hpp"
#include "cellmatrix/analysis/observer_files.hpp"
#include "cellmatrix/io/csv_writer.hpp"

namespace cellmatrix {

// adhesions.csv: per cell per sampled MCS the focal-adhesion summary (thesis ch. 4): number of
// cell sites, sites with N > N₀, ΣN, the free pool N_a, and a histogram of N over 10 bins of
// width N_b/10 (the last bin also holds N ≥ N_b); time_s = MCS·t_FA.
class AdhesionTableObserver final : public Observer {
 public:
  AdhesionTableObserver(const std::filesystem::path& path, const FocalAdhesionModel& model);
  std::string_view name() const override { return "adhesions_csv"; }
  void observe(const Observation& observation) override;
  void finish() override;
  void save_state(CheckpointWriter& out) const override { save_table_state(writer_, out); }
  void load_state(CheckpointReader& in) override { load_table_state(writer_, in); }

 private:
  const FocalAdhesionModel& model_;
  CsvWriter writer_;
};

}  // namespace cellmatrix
