#include "kinerr/app/csv.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <locale>
#include <sstream>

#include "kinerr/core/errors.hpp"

namespace kinerr {

namespace {

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return {};
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

enum class Cell { number, non_finite, empty, text };

/// Classifies a cell: "nan", "inf", "-Infinity" and overflowing literals (1e999) are numbers that
/// are not finite, so that a first record holding one is refused rather than taken as a header.
Cell classify(const std::string& cell, double& value) {
  if (cell.empty()) return Cell::empty;
  std::string lower = cell;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  const std::string unsigned_part = lower[0] == '+' || lower[0] == '-' ? lower.substr(1) : lower;
  if (unsigned_part == "nan" || unsigned_part == "inf" || unsigned_part == "infinity")
    return Cell::non_finite;
  std::istringstream in(cell);
  in.imbue(std::locale::classic());
  value = 0.0;
  if (!(in >> value)) {
    // num_get stores +-max on overflow: a number, but not a double.
    if (std::abs(value) == std::numeric_limits<double>::max() &&
        (in.clear(), (in >> std::ws).eof()))
      return Cell::non_finite;
    return Cell::text;
  }
  if (!(in >> std::ws).eof()) return Cell::text;
  return std::isfinite(value) ? Cell::number : Cell::non_finite;
}

}  // namespace

std::size_t CsvTable::column(const std::string& name, const std::string& field) const {
  for (std::size_t j = 0; j < header.size(); ++j)
    if (header[j] == name) return j;
  std::string names;
  for (const auto& h : header) names += (names.empty() ? "" : ", ") + h;
  throw InvalidInput(field,
                     source + " has no column '" + name + "'" +
                         (header.empty() ? " (it has no header)" : " (columns: " + names + ")"));
}

CsvTable parse_csv(const std::string& text, const std::string& source, const std::string& field) {
  CsvTable table;
  table.source = source;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  bool first = true;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0)
      line.erase(0, 3);  // a UTF-8 byte order mark
    const std::string content = trim(line);
    if (content.empty() || content[0] == '#') continue;
    const auto cells = split(content);
    const std::string where = source + " line " + std::to_string(number);
    std::vector<double> values(cells.size());
    std::vector<Cell> kinds(cells.size());
    for (std::size_t j = 0; j < cells.size(); ++j) kinds[j] = classify(cells[j], values[j]);
    const bool has_text = std::find(kinds.begin(), kinds.end(), Cell::text) != kinds.end();
    if (first && has_text) {  // a header of column names
      for (std::size_t j = 0; j < cells.size(); ++j) {
        if (cells[j].empty())
          throw InvalidInput(field,
                             where + ": header column " + std::to_string(j + 1) + " has no name");
        for (std::size_t k = 0; k < j; ++k)
          if (cells[k] == cells[j])
            throw InvalidInput(field, where + ": header names column '" + cells[j] + "' twice");
      }
      table.header = cells;
      first = false;
      continue;
    }
    const auto column_name = [&](std::size_t j) {
      return "column " + std::to_string(j + 1) +
             (j < table.header.size() ? " ('" + table.header[j] + "')" : std::string());
    };
    for (std::size_t j = 0; j < cells.size(); ++j) {
      if (kinds[j] == Cell::text || kinds[j] == Cell::empty)
        throw InvalidInput(field, where + ": every cell must be a number, " + column_name(j) +
                                      " holds '" + cells[j] + "'");
      if (kinds[j] == Cell::non_finite)
        throw InvalidInput(field, where + ": values must be finite, " + column_name(j) +
                                      " holds '" + cells[j] + "'");
    }
    const std::size_t expected = !table.rows.empty()     ? table.rows.front().size()
                                 : !table.header.empty() ? table.header.size()
                                                         : values.size();
    if (values.size() != expected)
      throw InvalidInput(field, where + ": has " + std::to_string(values.size()) +
                                    " values, expected " + std::to_string(expected));
    table.rows.push_back(std::move(values));
    table.lines.push_back(number);
    first = false;
  }
  if (table.rows.empty()) throw InvalidInput(field, source + " holds no data records");
  return table;
}

CsvTable read_csv(const std::filesystem::path& path, const std::string& field) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InvalidInput(field, path.string() + " is a directory, not a file");
  // Only regular files, read up to a bound: /dev/zero or a FIFO named in a configuration would
  // fill the memory or block (a fuzzing finding, tests/data/fuzz_regressions/).
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw InvalidInput(field, path.string() + " is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(field, "cannot read the file " + path.string());
  std::string text;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxCsvBytes)
      throw InvalidInput(
          field, path.string() + " is larger than " + std::to_string(kMaxCsvBytes >> 20) + " MiB");
  }
  return parse_csv(text, path.string(), field);
}

}  // namespace kinerr
