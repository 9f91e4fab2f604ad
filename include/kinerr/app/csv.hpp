#pragma once
// Small numeric CSV files: measured joint-angle errors and link end-frame errors.
//
// Format: comma-separated numbers, one record per line; blank lines and lines starting with '#'
// are ignored; the first non-comment line may be a header of column names (it is taken as a
// header if any of its cells is text that is not a number; "nan", "inf" and 1e999 are numbers,
// and refused as not finite). Header names are non-empty and distinct; a UTF-8 byte order mark
// is skipped. Every record must have as many cells as the first. Rules: docs/validation.md.
#include <filesystem>
#include <string>
#include <vector>

namespace kinerr {

struct CsvTable {
  std::string source;                     ///< file name, for messages
  std::vector<std::string> header;        ///< column names; empty if the file has none
  std::vector<std::vector<double>> rows;  ///< rows[i][j]: record i, column j
  std::vector<int> lines;                 ///< 1-based line number of each record

  std::size_t columns() const { return rows.empty() ? header.size() : rows.front().size(); }
  /// Index of the column called `name`. @throws InvalidInput naming `field` if there is none.
  std::size_t column(const std::string& name, const std::string& field) const;
};

/// Parses CSV text. @throws InvalidInput ("FIELD: SOURCE line N: problem") for a cell that is
/// not a finite number, records of different lengths, an empty or repeated header name, or no
/// records at all.
CsvTable parse_csv(const std::string& text, const std::string& source, const std::string& field);
/// Largest file read_csv() reads (measured samples are kilobytes).
inline constexpr std::size_t kMaxCsvBytes = std::size_t{64} << 20;

/// Reads and parses a file. @throws InvalidInput naming `field` and the path if it cannot be read,
/// is a directory or another non-regular file (a FIFO, a device), or is larger than kMaxCsvBytes.
CsvTable read_csv(const std::filesystem::path& path, const std::string& field);

}  // namespace kinerr
