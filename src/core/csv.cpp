#include "uneven/core/csv.hpp"

#include <cmath>
#include <map>

#include "uneven/core/error.hpp"
#include "uneven/core/text.hpp"

namespace uneven {

NumericRows parse_numeric_csv(const std::string& text, const std::string& source,
                              const std::vector<std::string>& columns) {
  std::string wanted;
  for (const auto& c : columns) wanted += (wanted.empty() ? "" : ",") + c;
  const std::string hint = " (expected a header with at least " + wanted + ")";
  const auto lines = split(text, '\n');
  std::size_t li = 0;
  while (li < lines.size() && trim(lines[li]).empty()) ++li;
  if (li == lines.size()) throw InputError(source + ": empty file" + hint);
  const auto header = split(trim(lines[li]), ',');
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[trim(header[i])] = i;
  std::vector<std::size_t> index;
  for (const auto& c : columns) {
    if (!col.count(c))
      throw InputError(source + ":" + std::to_string(li + 1) + ": missing column '" + c + "'" +
                       hint);
    index.push_back(col.at(c));
  }
  NumericRows out;
  for (std::size_t i = li + 1; i < lines.size(); ++i) {
    const std::string line = trim(lines[i]);
    if (line.empty()) continue;
    const auto cells = split(line, ',');
    const std::string at = source + ":" + std::to_string(i + 1);
    if (cells.size() != header.size())
      throw InputError(at + ": expected " + std::to_string(header.size()) + " fields, got " +
                       std::to_string(cells.size()));
    std::vector<double> row;
    for (std::size_t k = 0; k < columns.size(); ++k) {
      const std::string& cell = cells[index[k]];
      const auto d = parse_double(cell);
      if (!d || !std::isfinite(*d))
        throw InputError(at + ": column '" + columns[k] + "': expected a finite number, got '" +
                         trim(cell) + "'");
      row.push_back(*d);
    }
    out.values.push_back(std::move(row));
    out.lines.push_back(static_cast<int>(i + 1));
  }
  return out;
}

}  // namespace uneven
