// The standard observers of a run folder, one file each:
//   CellTableObserver     cells.csv (cell_table_observer.hpp)
//   AdhesionTableObserver adhesions.csv (adhesion_table_observer.hpp)
//   FrameObserver         frames/mcs_NNNNNN.png (frame_observer.hpp)
//   LatticeVtiObserver    lattice/mcs_NNNNNN.vti (lattice_vti_observer.hpp)
//   FieldVtiObserver      fields/mcs_NNNNNN.vti (field_vti_observer.hpp)
//   SubstrateVtiObserver  substrate/mcs_NNNNNN.vti (substrate_vti_observer.hpp)
// metrics.csv is metrics_observer.hpp; output_registry.hpp builds them all from scenario tables.
#pragma once

#include "cellmatrix/analysis/adhesion_table_observer.hpp"
#include "cellmatrix/analysis/cell_table_observer.hpp"
#include "cellmatrix/analysis/field_vti_observer.hpp"
#include "cellmatrix/analysis/frame_observer.hpp"
#include "cellmatrix/analysis/lattice_vti_observer.hpp"
#include "cellmatrix/analysis/substrate_vti_observer.hpp"
