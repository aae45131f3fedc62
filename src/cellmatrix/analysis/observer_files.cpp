#include "cellmatrix/analysis/observer_files.hpp"

#include <fmt/format.h>

namespace cellmatrix {

std::string mcs_file_name(std::int64_t mcs, const std::string& extension) {
  return fmt::format("mcs_{:06d}.{}", mcs, extension);
}

void save_table_state(const CsvWriter& writer, CheckpointWriter& out) {
  out.write(writer.committed_bytes());
  out.write(static_cast<std::uint64_t>(writer.rows_written()));
}

void load_table_state(CsvWriter& writer, CheckpointReader& in) {
  const auto bytes = in.read<std::uint64_t>();
  const auto rows = in.read<std::uint64_t>();
  writer.resume_at(bytes, static_cast<std::size_t>(rows));
}

void write_vti_frame(const std::filesystem::path& directory, std::int64_t mcs, int width,
                     int height, double spacing_um, const std::vector<VtiField>& fields,
                     VtiEncoding encoding) {
  write_vti_atomically(directory / mcs_file_name(mcs, "vti"), width, height, spacing_um, fields,
                       encoding);
  write_pvd_series(directory);
}

}  // namespace cellmatrix
