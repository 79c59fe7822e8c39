#include "io/csv.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <ostream>
#include <set>
#include <string_view>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace pdshell {

namespace {

std::string_view trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> parts;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    parts.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return parts;
}

// from_chars: exact, locale-independent; it rejects a leading '+', which we allow.
bool parse_double(std::string_view s, double& v) {
  if (s.size() > 1 && s.front() == '+' && s[1] != '-') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  return res.ec == std::errc() && res.ptr == s.data() + s.size();
}

}  // namespace

void write_csv_rows(const std::filesystem::path& path, const std::vector<std::string>& columns,
                    const std::vector<std::vector<double>>& rows) {
  std::vector<std::vector<double>> cols(columns.size());
  for (const auto& r : rows) {
    if (r.size() != columns.size())
      throw Error(path.string(), "internal: a row of " + std::to_string(r.size()) +
                                     " values for " + std::to_string(columns.size()) + " columns");
    for (std::size_t k = 0; k < r.size(); ++k) cols[k].push_back(r[k]);
  }
  std::vector<const std::vector<double>*> data;
  for (const auto& c : cols) data.push_back(&c);
  write_csv(path, columns, data);
}

void write_csv(const std::filesystem::path& path, const std::vector<std::string>& columns,
               const std::vector<const std::vector<double>*>& data) {
  const std::string where = path.string();
  if (columns.empty()) throw Error(where, "no columns to write");
  if (columns.size() != data.size()) {
    throw Error(where, std::to_string(columns.size()) + " column names but " +
                           std::to_string(data.size()) + " data columns");
  }
  std::set<std::string> seen;
  for (size_t j = 0; j < columns.size(); ++j) {
    const std::string& c = columns[j];
    if (c.empty() || c.find_first_of(",\"\r\n") != std::string::npos || trim(c) != c) {
      throw Error(where, "invalid column name '" + c + "'");
    }
    if (!seen.insert(c).second) throw Error(where, "duplicate column name '" + c + "'");
    if (data[j] == nullptr) throw Error(where, "column '" + c + "' has no data (null pointer)");
    if (data[j]->size() != data[0]->size()) {
      throw Error(where, "column '" + c + "' has " + std::to_string(data[j]->size()) +
                             " values but '" + columns[0] + "' has " +
                             std::to_string(data[0]->size()));
    }
  }
  write_file_atomic(path, [&](std::ostream& out) {
    std::string line;
    for (size_t j = 0; j < columns.size(); ++j) line += (j ? "," : "") + columns[j];
    out << line << '\n';
    char buf[64];
    const size_t n_rows = data[0]->size();
    for (size_t i = 0; i < n_rows; ++i) {
      line.clear();
      for (size_t j = 0; j < data.size(); ++j) {
        if (j) line += ',';
        const auto res =
            std::to_chars(buf, buf + sizeof buf, (*data[j])[i], std::chars_format::general, 12);
        line.append(buf, res.ptr);
      }
      line += '\n';
      out << line;
    }
  });
}

const std::vector<double>& CsvTable::col(const std::string& name) const {
  for (size_t j = 0; j < columns.size(); ++j) {
    if (columns[j] == name) return cols[j];
  }
  std::string present;
  for (const auto& c : columns) present += (present.empty() ? "" : ", ") + c;
  throw Error(source, "no column '" + name + "' (columns: " + present + ")");
}

bool CsvTable::has(const std::string& name) const {
  for (const auto& c : columns) {
    if (c == name) return true;
  }
  return false;
}

CsvTable read_csv(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(file, std::string("cannot open: ") + std::strerror(errno));
  CsvTable t;
  t.source = file;
  std::string raw;
  size_t line_no = 0;
  bool have_header = false;
  const auto at = [&] { return file + ":" + std::to_string(line_no); };
  while (std::getline(in, raw)) {
    ++line_no;
    std::string_view line = raw;
    if (line_no == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);  // UTF-8 BOM
    line = trim(line);
    if (line.empty() || line.front() == '#') continue;
    const auto parts = split(line);
    if (!have_header) {
      std::set<std::string_view> seen;
      for (const auto& p : parts) {
        if (p.empty()) throw Error(at(), "empty column name in header");
        if (!seen.insert(p).second) {
          throw Error(at(), "duplicate column name '" + std::string(p) + "'");
        }
        t.columns.emplace_back(p);
      }
      t.cols.resize(t.columns.size());
      have_header = true;
      continue;
    }
    if (parts.size() != t.columns.size()) {
      throw Error(at(), std::to_string(parts.size()) + " fields, expected " +
                            std::to_string(t.columns.size()) + " (one per header column)");
    }
    for (size_t j = 0; j < parts.size(); ++j) {
      double v;
      if (!parse_double(parts[j], v)) {
        throw Error(at(),
                    "column '" + t.columns[j] + "': not a number: '" + std::string(parts[j]) + "'");
      }
      t.cols[j].push_back(v);
    }
  }
  if (in.bad()) throw Error(file, "read error");
  if (!have_header) throw Error(file, "empty file: no header line");
  return t;
}

}  // namespace pdshell
