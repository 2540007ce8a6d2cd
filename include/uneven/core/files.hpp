#pragma once
/// Whole-file writes with the project's error messages (RunError naming the path).
#include <string>

namespace uneven {

/// Writes `text` to `path` (created or truncated).
void write_text_file(const std::string& path, const std::string& text);
/// The same through `path`.tmp renamed into place: a reader sees the old file or the new one,
/// never a part.
void write_text_file_atomically(const std::string& path, const std::string& text);

}  // namespace uneven
