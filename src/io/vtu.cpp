#include "io/vtu.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <ostream>
#include <set>
#include <string_view>

#include <zlib.h>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace pdshell {

namespace {

constexpr const char* kByteOrder =
    std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";

std::string xml_escape(std::string_view s) {
  std::string r;
  r.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        r += "&amp;";
        break;
      case '<':
        r += "&lt;";
        break;
      case '>':
        r += "&gt;";
        break;
      case '"':
        r += "&quot;";
        break;
      case '\'':
        r += "&apos;";
        break;
      default:
        r += c;
    }
  }
  return r;
}

std::string format_double(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  return std::string(buf, res.ptr);  // to_chars: locale-independent, unlike printf
}

// The appended section: each array is appended compressed, and its DataArray tag names its
// offset there (bytes after the '_' that opens the section).
class Appended {
 public:
  explicit Appended(std::string where) : where_(std::move(where)) {}

  // vtkZLibDataCompressor's layout: the UInt64 header [blocks, block size, last block's size if
  // partial (0: full), compressed size of each block], then the blocks, each a zlib stream.
  template <typename T>
  void array(std::string& xml, const char* type, const std::string& name, int n_components,
             const T* data, size_t n_values) {
    xml += "        <DataArray type=\"";
    xml += type;
    xml += "\" Name=\"" + xml_escape(name) + "\" NumberOfComponents=\"" +
           std::to_string(n_components) + "\" format=\"appended\" offset=\"" +
           std::to_string(data_.size()) + "\"/>\n";
    const size_t n_bytes = n_values * sizeof(T);
    const size_t n_blocks = (n_bytes + kBlock - 1) / kBlock;
    std::vector<uint64_t> header(3 + n_blocks);
    header[0] = n_blocks;
    header[1] = kBlock;
    header[2] = n_bytes % kBlock;
    const size_t head = data_.size();
    data_.resize(head + header.size() * sizeof(uint64_t));
    const auto* src = reinterpret_cast<const Bytef*>(data);
    for (size_t b = 0; b < n_blocks; ++b) {
      const size_t len = std::min(kBlock, n_bytes - b * kBlock);
      uLongf clen = compressBound(static_cast<uLong>(len));
      const size_t at = data_.size();
      data_.resize(at + clen);
      const int rc = compress2(reinterpret_cast<Bytef*>(data_.data() + at), &clen,
                               src + b * kBlock, static_cast<uLong>(len), kLevel);
      if (rc != Z_OK)
        throw Error(where_, "zlib compression failed (code " + std::to_string(rc) + ")");
      data_.resize(at + clen);
      header[3 + b] = clen;
    }
    std::memcpy(data_.data() + head, header.data(), header.size() * sizeof(uint64_t));
  }

  const std::string& data() const { return data_; }

 private:
  static constexpr size_t kBlock = 32768;  // VTK's block size
  static constexpr int kLevel = Z_BEST_SPEED;  // level 6 saves 1% on doubles, at twice the time
  std::string where_;
  std::string data_;
};

void check_name(const std::string& where, const std::string& name, std::set<std::string>& seen) {
  if (name.empty()) throw Error(where, "a point field has an empty name");
  if (!seen.insert(name).second) throw Error(where, "duplicate point field name '" + name + "'");
}

}  // namespace

void write_vtu(const std::filesystem::path& path, const std::vector<std::array<double, 3>>& x,
               const std::vector<PointField>& fields,
               const std::vector<IntPointField>& int_fields, const VtuCells& cells) {
  const std::string where = path.string();
  const size_t n = x.size();
  std::set<std::string> names;
  // Validate everything before touching the file system, so a bad call leaves no file.
  for (const auto& f : fields) {
    check_name(where, f.name, names);
    if (f.n_components < 1) {
      throw Error(where, "field '" + f.name + "': n_components must be >= 1, got " +
                             std::to_string(f.n_components));
    }
    const size_t expected = n * static_cast<size_t>(f.n_components);
    if (f.values.size() != expected) {
      throw Error(where, "field '" + f.name + "' has " + std::to_string(f.values.size()) +
                             " values, expected " + std::to_string(n) + " points x " +
                             std::to_string(f.n_components) +
                             " components = " + std::to_string(expected));
    }
  }
  for (const auto& f : int_fields) {
    check_name(where, f.name, names);
    if (f.values.size() != n) {
      throw Error(where, "int field '" + f.name + "' has " + std::to_string(f.values.size()) +
                             " values, expected one per point (" + std::to_string(n) + ")");
    }
  }
  const bool given = !cells.types.empty() || !cells.connectivity.empty() || !cells.offsets.empty();
  VtuCells vertices;  // no cells given: vertex i is point i
  if (!given) {
    vertices.types.assign(n, 1);
    vertices.connectivity.resize(n);
    vertices.offsets.resize(n);
    for (size_t i = 0; i < n; ++i) {
      vertices.connectivity[i] = static_cast<int64_t>(i);
      vertices.offsets[i] = static_cast<int64_t>(i + 1);
    }
  }
  const VtuCells& cl = given ? cells : vertices;
  if (cl.offsets.size() != cl.types.size())
    throw Error(where, std::to_string(cl.types.size()) + " cell types but " +
                           std::to_string(cl.offsets.size()) + " cell offsets");
  for (size_t c = 0, begin = 0; c < cl.types.size(); ++c) {
    const int want = cl.types[c] == 1 ? 1 : cl.types[c] == 5 ? 3 : cl.types[c] == 9 ? 4 : 0;
    const std::string cell = "cell " + std::to_string(c);
    if (want == 0)
      throw Error(where, cell + ": unknown VTK cell type " + std::to_string(cl.types[c]) +
                             " (known: 1 vertex, 5 triangle, 9 quad)");
    if (cl.offsets[c] != static_cast<int64_t>(begin + want) ||
        cl.offsets[c] > static_cast<int64_t>(cl.connectivity.size()))
      throw Error(where, cell + ": its offset " + std::to_string(cl.offsets[c]) +
                             " does not end its " + std::to_string(want) + " points");
    for (size_t k = begin; k < begin + want; ++k)
      if (cl.connectivity[k] < 0 || cl.connectivity[k] >= static_cast<int64_t>(n))
        throw Error(where, cell + ": point id " + std::to_string(cl.connectivity[k]) +
                               " out of range (" + std::to_string(n) + " points)");
    begin += want;
  }
  if (!cl.offsets.empty() ? cl.offsets.back() != static_cast<int64_t>(cl.connectivity.size())
                          : !cl.connectivity.empty())
    throw Error(where, "the cells use " +
                           std::to_string(cl.offsets.empty() ? 0 : cl.offsets.back()) +
                           " point ids, the connectivity has " +
                           std::to_string(cl.connectivity.size()));

  // The XML part names every array's place in the appended data, so the data goes first.
  Appended app(where);
  std::string xml;
  xml += std::string("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
                     "byte_order=\"") + kByteOrder +
         "\" header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\">\n"
         "  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"" + std::to_string(n) +
         "\" NumberOfCells=\"" + std::to_string(cl.types.size()) + "\">\n      <PointData>\n";
  for (const auto& f : fields)
    app.array(xml, "Float64", f.name, f.n_components, f.values.data(), f.values.size());
  for (const auto& f : int_fields)
    app.array(xml, "Int32", f.name, 1, f.values.data(), f.values.size());
  xml += "      </PointData>\n      <Points>\n";
  static_assert(sizeof(std::array<double, 3>) == 3 * sizeof(double));  // contiguous xyz
  app.array(xml, "Float64", "Points", 3, n > 0 ? x[0].data() : nullptr, 3 * n);
  xml += "      </Points>\n      <Cells>\n";
  // Int64 ids so large clouds cannot overflow.
  app.array(xml, "Int64", "connectivity", 1, cl.connectivity.data(), cl.connectivity.size());
  app.array(xml, "Int64", "offsets", 1, cl.offsets.data(), cl.offsets.size());
  app.array(xml, "UInt8", "types", 1, cl.types.data(), cl.types.size());
  xml += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n"
         "  <AppendedData encoding=\"raw\">\n   _";
  write_file_atomic(path, [&](std::ostream& out) {
    out.write(xml.data(), static_cast<std::streamsize>(xml.size()));
    out.write(app.data().data(), static_cast<std::streamsize>(app.data().size()));
    // The newline ends the raw data (readers such as meshio cut it there).
    out << "\n  </AppendedData>\n</VTKFile>\n";
  });
}

void write_pvd(const std::filesystem::path& path,
               const std::vector<std::pair<double, std::string>>& steps) {
  const std::string where = path.string();
  for (size_t i = 0; i < steps.size(); ++i) {
    if (!std::isfinite(steps[i].first)) {
      throw Error(where, "step " + std::to_string(i) + " has a non-finite time");
    }
    if (steps[i].second.empty()) {
      throw Error(where, "step " + std::to_string(i) + " has an empty file name");
    }
  }
  write_file_atomic(path, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"" << kByteOrder << "\">\n"
        << "  <Collection>\n";
    for (const auto& [t, file] : steps) {
      out << "    <DataSet timestep=\"" << format_double(t) << "\" group=\"\" part=\"0\" file=\""
          << xml_escape(file) << "\"/>\n";
    }
    out << "  </Collection>\n"
        << "</VTKFile>\n";
  });
}

}  // namespace pdshell
