// What the observers of a run folder share: file names by MCS and the checkpoint state of a
// CSV table they write.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "cellmatrix/core/checkpoint_archive.hpp"
#include "cellmatrix/io/csv_writer.hpp"
#include "cellmatrix/io/vti_writer.hpp"

namespace cellmatrix {

// Checkpoint state of a CSV table written by an observer (CsvWriter::committed_bytes, rows).
void save_table_state(const CsvWriter& writer, CheckpointWriter& out);
void load_table_state(CsvWriter& writer, CheckpointReader& in);

// "mcs_000120.png" style names (6 digits, more when needed).
std::string mcs_file_name(std::int64_t mcs, const std::string& extension);

// DIRECTORY/mcs_NNNNNN.vti and the ParaView series DIRECTORY.pvd listing every VTI of the
// folder, both written atomically (a killed run leaves a series of its complete files).
void write_vti_frame(const std::filesystem::path& directory, std::int64_t mcs, int width,
                     int height, double spacing_um, const std::vector<VtiField>& fields,
                     VtiEncoding encoding);

}  // namespace cellmatrix
