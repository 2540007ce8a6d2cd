#include "uneven/core/files.hpp"

#include <filesystem>
#include <fstream>

#include "uneven/core/error.hpp"

namespace uneven {
namespace {

/// Writes `file`; errors name `shown` (the path the caller asked for).
void write_to(const std::string& file, const std::string& shown, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw RunError(shown + ": cannot create file");
  out << text;
  out.flush();
  if (!out) throw RunError(shown + ": write failed (disk full?)");
}

}  // namespace

void write_text_file(const std::string& path, const std::string& text) {
  write_to(path, path, text);
}

void write_text_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  write_to(tmp, path, text);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw RunError(path + ": cannot move into place: " + ec.message());
}

}  // namespace uneven
