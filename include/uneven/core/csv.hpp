#pragma once
/// Numeric CSV input (query poses, trajectories): a header naming at least the wanted columns (any
/// order, other columns ignored), then rows of finite numbers in those columns.
#include <string>
#include <vector>

namespace uneven {

struct NumericRows {
  std::vector<std::vector<double>> values;  ///< per row, the wanted columns in the asked order
  std::vector<int> lines;                   ///< 1-based line of each row, for later checks
};

/// Throws InputError naming `source`, the line and the column: empty text, a missing column, a
/// row with another field count, a value that is not a finite number.
NumericRows parse_numeric_csv(const std::string& text, const std::string& source,
                              const std::vector<std::string>& columns);

}  // namespace uneven
