// Per-MCS files of a run folder (mcs_files.hpp).
#include "cellmatrix/io/mcs_files.hpp"

#include <string>

namespace cellmatrix {

std::map<long long, std::filesystem::path> files_by_mcs(const std::filesystem::path& directory,
                                                        std::string_view extension) {
  std::map<long long, std::filesystem::path> files;
  if (!std::filesystem::is_directory(directory)) return files;
  const std::string suffix = "." + std::string(extension);
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    const std::string name = entry.path().filename().string();
    if (!name.starts_with("mcs_") || !name.ends_with(suffix)) continue;
    const std::string digits = name.substr(4, name.size() - 4 - suffix.size());
    if (digits.empty() || digits.size() > 18 ||
        digits.find_first_not_of("0123456789") != std::string::npos) {
      continue;
    }
    files[std::stoll(digits)] = entry.path();
  }
  return files;
}

}  // namespace cellmatrix
