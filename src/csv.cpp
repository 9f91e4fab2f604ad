#include "kinerr/csv.hpp"

#include <cmath>
#include <fstream>
#include <locale>
#include <sstream>

#include "kinerr/errors.hpp"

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

bool to_number(const std::string& cell, double& value) {
  if (cell.empty()) return false;
  std::istringstream in(cell);
  in.imbue(std::locale::classic());
  return static_cast<bool>(in >> value) && (in >> std::ws).eof();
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
    const std::string content = trim(line);
    if (content.empty() || content[0] == '#') continue;
    const auto cells = split(content);
    std::vector<double> values(cells.size());
    bool numeric = true;
    for (std::size_t j = 0; j < cells.size(); ++j)
      numeric = numeric && to_number(cells[j], values[j]);
    if (first && !numeric) {
      table.header = cells;
      first = false;
      continue;
    }
    const std::string where = source + " line " + std::to_string(number);
    if (!numeric)
      throw InvalidInput(field, where + ": every cell must be a number: '" + content + "'");
    for (double v : values)
      if (!std::isfinite(v)) throw InvalidInput(field, where + ": values must be finite");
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
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(field, "cannot read the file " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return parse_csv(text.str(), path.string(), field);
}

}  // namespace kinerr
