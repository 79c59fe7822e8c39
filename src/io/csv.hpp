// Plain numeric CSV: one header line of column names, then rows of numbers.
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace pdshell {

// Writes columns of equal length with 12 significant digits (round-trips to ~1e-12 relative).
// Column names must be non-empty and contain no ',', quote or line break (no quoting is done).
// Throws pdshell::Error(path, ...) on bad input or I/O failure. Written atomically.
void write_csv(const std::filesystem::path& path, const std::vector<std::string>& columns,
               const std::vector<const std::vector<double>*>& data);
// The same from rows (each of columns.size() values): logs and histories built row by row.
void write_csv_rows(const std::filesystem::path& path, const std::vector<std::string>& columns,
                    const std::vector<std::vector<double>>& rows);

// A CSV read column-wise.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> cols;  // cols[j] holds column columns[j]
  std::string source;                     // the file read, for error messages

  // The column called `name`; throws pdshell::Error naming the file and the columns present.
  const std::vector<double>& col(const std::string& name) const;
  bool has(const std::string& name) const;
  size_t n_rows() const { return cols.empty() ? 0 : cols.front().size(); }
};

// Reads a CSV written by write_csv or by other tools: fields separated by ',', surrounding
// blanks and CRLF line ends tolerated, blank lines and lines starting with '#' skipped, numbers
// in C syntax (also nan, inf). Throws pdshell::Error("<file>:<line>", ...) on malformed input.
CsvTable read_csv(const std::filesystem::path& path);

}  // namespace pdshell
