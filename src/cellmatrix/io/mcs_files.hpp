// The per-MCS files of a run folder (frames/mcs_NNNNNN.png, lattice/mcs_NNNNNN.vti, ...), found
// by name: the movie, the report and the ParaView series list them the same way.
#pragma once

#include <filesystem>
#include <map>
#include <string_view>

namespace cellmatrix {

// Every DIRECTORY/mcs_<digits>.<extension>, by MCS (ascending); empty if the folder is
// missing. Other names are ignored.
std::map<long long, std::filesystem::path> files_by_mcs(const std::filesystem::path& directory,
                                                        std::string_view extension);

}  // namespace cellmatrix
