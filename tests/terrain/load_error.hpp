#pragma once
// The message of a cloud file that must not load, for the terrain readers' bad-input tests.
#include <gtest/gtest.h>

#include <string>

#include "uneven/core/error.hpp"
#include "uneven/terrain/cloud.hpp"

namespace uneven::terrain::test_detail {

/// load_cloud's InputError message for `path` (which it must name); a test failure and "" when
/// the file loads.
inline std::string load_error(const std::string& path, const LoadOptions& options = {}) {
  try {
    load_cloud(path, nullptr, options);
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    return msg;
  }
  ADD_FAILURE() << "expected InputError for " << path;
  return "";
}

}  // namespace uneven::terrain::test_detail
