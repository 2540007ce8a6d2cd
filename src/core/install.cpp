#include "uneven/core/install.hpp"

#include <filesystem>

namespace uneven {

std::string installed_data_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  const std::filesystem::path data = exe.parent_path().parent_path() / "share" / "uneven";
  return std::filesystem::is_directory(data, ec) ? data.string() : "";
}

std::string shipped_file(const std::string& relative) {
  std::error_code ec;
  if (std::filesystem::exists(relative, ec)) return relative;
  const std::string data = installed_data_dir();
  if (!data.empty() && std::filesystem::exists(data + "/" + relative, ec))
    return data + "/" + relative;
  return relative;
}

}  // namespace uneven
