#pragma once
/// Where the files that come with the tool are: beside the build (a source checkout) or under
/// the install prefix (`cmake --install`, scripts/setup.sh puts it in /usr/local).
#include <string>

namespace uneven {

/// <prefix>/share/uneven when the running binary is <prefix>/bin/uneven and that folder exists,
/// else empty.
std::string installed_data_dir();

/// A file shipped with the tool, `relative` to the source tree or to the installed data dir
/// (e.g. "scenes/default.yaml"): `relative` itself when it exists from the current folder, else
/// the installed copy when it exists, else `relative` unchanged (its error names it).
std::string shipped_file(const std::string& relative);

}  // namespace uneven
