#pragma once
// Private to the bench module: summary.csv and report.md of a results folder.
#include <string>
#include <vector>

namespace uneven::bench {

/// How a folder's summary came about: who wrote it, and whether it covers the whole run.
struct Provenance {
  std::string title;   ///< the scenario's name
  std::string writer;  ///< "uneven bench" or "uneven merge"
  bool complete = true;
  std::string why_incomplete;
};

/// Recomputes summary.csv from the folder's runs.csv (with the variants' baselines and one
/// column per key a variant sets) and writes report.md, figures linked when there are any.
void finish_folder(const std::string& dir, const std::vector<std::string>& names,
                   const Provenance& p);

}  // namespace uneven::bench
