// What the observers of a run folder share: file names by MCS and the checkpoint state of a
// CSV table they write.
#pragma once

#include <cstdint>
#include <string>

#include "cellmatrix/core/checkpoint_archive.hpp"
#include "cellmatrix/io/csv_writer.hpp"

namespace cellmatrix {

// Checkpoint state of a CSV table written by an observer (CsvWriter::committed_bytes, rows).
void save_table_state(const CsvWriter& writer, CheckpointWriter& out);
void load_table_state(CsvWriter& writer, CheckpointReader& in);

// "mcs_000120.png" style names (6 digits, more when needed).
std::string mcs_file_name(std::int64_t mcs, const std::string& extension);

}  // namespace cellmatrix
