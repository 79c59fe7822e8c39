// Output files: atomic writes, VTU/PVD structure, compressed payloads and surface cells read
// back exactly, CSV round trips.
#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <zlib.h>

#include "core/error.hpp"
#include "geometry/surface.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/json.hpp"
#include "io/output.hpp"
#include "io/vtu.hpp"
#include "points/point_cloud.hpp"

namespace fs = std::filesystem;
using pdshell::Error;

namespace {

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ =
        fs::temp_directory_path() /
        ("pdshell_test_io_" + std::string(info ? info->name() : "x") + "_" + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// A reader of the VTU layout (raw appended data, zlib blocks, UInt64 headers), written from the
// VTK file-format spec and independent of the writer: every array's header is checked, its
// blocks are inflated to exactly the sizes the header gives, and the arrays must tile the
// appended section with nothing left over.
struct VtuArray {
  std::string section;  // PointData, Points or Cells
  std::string type, name;
  int n_components = 0;
  std::string bytes;  // the inflated values
  std::uint64_t n_blocks = 0, block_size = 0, last_size = 0;
};

struct Vtu {
  std::string head;  // the XML before the appended data
  std::vector<VtuArray> arrays;

  std::string attribute(const std::string& key) const { return attribute_of(head, key); }
  const VtuArray* find(const std::string& section, const std::string& name) const {
    for (const auto& a : arrays)
      if (a.section == section && a.name == name) return &a;
    ADD_FAILURE() << "no array " << section << "/" << name;
    return nullptr;
  }
  template <typename T>
  std::vector<T> values(const std::string& section, const std::string& name) const {
    const VtuArray* a = find(section, name);
    if (!a) return {};
    EXPECT_EQ(a->bytes.size() % sizeof(T), 0u) << name;
    std::vector<T> v(a->bytes.size() / sizeof(T));
    if (!v.empty()) std::memcpy(v.data(), a->bytes.data(), v.size() * sizeof(T));
    return v;
  }

  // The value of ` key="..."` in the first tag of `text` that has it.
  static std::string attribute_of(const std::string& text, const std::string& key) {
    const std::string k = " " + key + "=\"";
    const size_t at = text.find(k);
    if (at == std::string::npos) return "";
    const size_t b = at + k.size();
    return text.substr(b, text.find('"', b) - b);
  }
};

std::uint64_t word_at(const std::string& s, size_t at) {
  std::uint64_t w = 0;
  if (at + sizeof w > s.size()) throw std::runtime_error("header past the end of the data");
  std::memcpy(&w, s.data() + at, sizeof w);
  return w;
}

Vtu read_vtu(const fs::path& path) {
  const std::string raw = slurp(path);
  Vtu v;
  const std::string open = "<AppendedData encoding=\"raw\">";
  const size_t app = raw.find(open);
  if (app == std::string::npos) throw std::runtime_error("no raw AppendedData");
  const size_t underscore = raw.find('_', app + open.size());
  if (underscore == std::string::npos) throw std::runtime_error("no '_' opening the data");
  const std::string tail = "\n  </AppendedData>\n</VTKFile>\n";
  if (raw.size() < tail.size() || raw.compare(raw.size() - tail.size(), tail.size(), tail) != 0)
    throw std::runtime_error("the file does not end with the appended data's close");
  v.head = raw.substr(0, app);
  const std::string data = raw.substr(underscore + 1, raw.size() - tail.size() - underscore - 1);
  size_t pos = 0, expected_offset = 0;
  while ((pos = v.head.find("<DataArray", pos)) != std::string::npos) {
    const std::string tag = v.head.substr(pos, v.head.find('>', pos) - pos + 1);
    VtuArray a;
    size_t best = 0;
    for (const char* s : {"<PointData>", "<Points>", "<Cells>"}) {
      const size_t at = v.head.rfind(s, pos);
      if (at != std::string::npos && at >= best)
        best = at, a.section = std::string(s + 1, std::strlen(s) - 2);  // the tag's name
    }
    a.type = Vtu::attribute_of(tag, "type");
    a.name = Vtu::attribute_of(tag, "Name");
    a.n_components = std::stoi(Vtu::attribute_of(tag, "NumberOfComponents"));
    EXPECT_EQ(Vtu::attribute_of(tag, "format"), "appended") << tag;
    const size_t offset = std::stoull(Vtu::attribute_of(tag, "offset"));
    EXPECT_EQ(offset, expected_offset) << tag;  // the arrays follow each other, no gaps
    // Header: [blocks, block size, last block's size if partial (0: full), compressed sizes].
    a.n_blocks = word_at(data, offset);
    a.block_size = word_at(data, offset + 8);
    a.last_size = word_at(data, offset + 16);
    EXPECT_LT(a.last_size, a.block_size) << tag;
    size_t at = offset + 8 * (3 + a.n_blocks);
    for (std::uint64_t b = 0; b < a.n_blocks; ++b) {
      const std::uint64_t csize = word_at(data, offset + 8 * (3 + b));
      const std::uint64_t usize =
          b + 1 == a.n_blocks && a.last_size != 0 ? a.last_size : a.block_size;
      if (at + csize > data.size()) throw std::runtime_error("a block past the end of the data");
      std::string block(usize, '\0');
      uLongf got = static_cast<uLongf>(usize);
      const int rc = uncompress(reinterpret_cast<Bytef*>(block.data()), &got,
                                reinterpret_cast<const Bytef*>(data.data() + at), csize);
      EXPECT_EQ(rc, Z_OK) << tag << " block " << b;
      EXPECT_EQ(got, usize) << tag << " block " << b;
      a.bytes += block;
      at += csize;
    }
    expected_offset = at;
    v.arrays.push_back(std::move(a));
    pos += tag.size();
  }
  EXPECT_EQ(expected_offset, data.size()) << "the arrays do not fill the appended data";
  return v;
}

bool tmp_files_in(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".tmp") return true;
  }
  return false;
}

}  // namespace

TEST(Io, VtuWritesExactBinaryArrays) {
  TempDir dir;
  const fs::path file = dir.path() / "step_0001.vtu";
  const std::vector<std::array<double, 3>> x = {
      {0.0, 0.0, 0.0}, {0.1, 1.0 / 3.0, -2.5e-300}, {std::numbers::pi, -1e300, 7.0}};
  // Values chosen to need all 17 digits: any decimal detour would change them.
  const std::vector<double> damage = {0.1, 2.0 / 3.0, std::nextafter(1.0, 2.0)};
  const std::vector<double> u = {1.0, 2.0, 3.0,        -0.0, 1e-310, std::sqrt(2.0),
                                 4.0, 5.0, 6.0 + 1e-15};
  pdshell::write_vtu(file, x, {{"damage", 1, damage}, {"u", 3, u}}, {{"id", {7, -8, 9}}});

  ASSERT_TRUE(fs::exists(file));
  EXPECT_FALSE(fs::exists(dir.path() / "step_0001.vtu.tmp"));
  EXPECT_FALSE(tmp_files_in(dir.path()));

  const Vtu v = read_vtu(file);
  EXPECT_NE(v.head.find("type=\"UnstructuredGrid\""), std::string::npos);
  EXPECT_EQ(v.attribute("header_type"), "UInt64");
  EXPECT_EQ(v.attribute("compressor"), "vtkZLibDataCompressor");
  EXPECT_EQ(v.attribute("NumberOfPoints"), "3");
  EXPECT_EQ(v.attribute("NumberOfCells"), "3");
  ASSERT_EQ(v.arrays.size(), 7u);  // damage, u, id, points, connectivity, offsets, types

  const auto u_read = v.values<double>("PointData", "u");
  ASSERT_EQ(u_read.size(), u.size());
  for (size_t i = 0; i < u.size(); ++i) {
    EXPECT_EQ(std::memcmp(&u_read[i], &u[i], sizeof(double)), 0) << "u[" << i << "]";
  }
  EXPECT_EQ(v.find("PointData", "u")->n_components, 3);
  EXPECT_EQ(v.find("PointData", "u")->type, "Float64");
  EXPECT_EQ(v.values<double>("PointData", "damage"), damage);
  EXPECT_EQ(v.find("PointData", "id")->type, "Int32");
  EXPECT_EQ(v.values<int32_t>("PointData", "id"), (std::vector<int32_t>{7, -8, 9}));

  const auto pts = v.values<double>("Points", "Points");
  ASSERT_EQ(pts.size(), 9u);
  for (size_t i = 0; i < 3; ++i) {
    for (size_t c = 0; c < 3; ++c) EXPECT_EQ(pts[3 * i + c], x[i][c]);
  }
  // No cells given: one vertex per point.
  EXPECT_EQ(v.values<int64_t>("Cells", "connectivity"), (std::vector<int64_t>{0, 1, 2}));
  EXPECT_EQ(v.values<int64_t>("Cells", "offsets"), (std::vector<int64_t>{1, 2, 3}));
  EXPECT_EQ(v.values<uint8_t>("Cells", "types"), (std::vector<uint8_t>{1, 1, 1}));
}

// The compression header of the VTK spec: blocks of 32 KiB, the last one's size when partial
// (0 when full), one compressed size per block; arrays of several blocks round-trip exactly.
TEST(Io, VtuCompressedBlocksFollowTheSpec) {
  TempDir dir;
  const fs::path file = dir.path() / "blocks.vtu";
  const size_t n = 5000;
  std::vector<std::array<double, 3>> x(n);
  std::vector<double> a(4096), u(3 * n);
  std::vector<int32_t> id(n);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> dist(-1.0, 1.0);
  for (auto& p : x) p = {dist(rng), dist(rng), dist(rng)};
  for (auto& w : u) w = dist(rng);
  for (size_t i = 0; i < n; ++i) id[i] = static_cast<int32_t>(i * 2654435761u);
  pdshell::write_vtu(file, x, {{"u", 3, u}}, {{"id", id}});
  const Vtu v = read_vtu(file);
  const VtuArray* ua = v.find("PointData", "u");
  ASSERT_NE(ua, nullptr);
  EXPECT_EQ(ua->block_size, 32768u);
  EXPECT_EQ(ua->n_blocks, 4u);                      // 120 000 bytes
  EXPECT_EQ(ua->last_size, 120000u - 3 * 32768u);  // partial
  EXPECT_EQ(v.values<double>("PointData", "u"), u);
  EXPECT_EQ(v.values<int32_t>("PointData", "id"), id);
  const auto pts = v.values<double>("Points", "Points");
  ASSERT_EQ(pts.size(), 3 * n);
  EXPECT_EQ(std::memcmp(pts.data(), x.data(), pts.size() * sizeof(double)), 0);

  // 4096 doubles fill one block exactly: the last size is 0.
  for (auto& w : a) w = dist(rng);
  pdshell::write_vtu(file, std::vector<std::array<double, 3>>(x.begin(), x.begin() + 4096),
                     {{"a", 1, a}});
  const Vtu w = read_vtu(file);
  EXPECT_EQ(w.find("PointData", "a")->n_blocks, 1u);
  EXPECT_EQ(w.find("PointData", "a")->last_size, 0u);
  EXPECT_EQ(w.values<double>("PointData", "a"), a);
}

TEST(Io, VtuWritesGivenCellsAndRejectsMalformedOnes) {
  TempDir dir;
  const fs::path file = dir.path() / "cells.vtu";
  const std::vector<std::array<double, 3>> x = {
      {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0}, {3, 3, 3}};
  pdshell::VtuCells cells{{9, 5, 1}, {0, 1, 2, 3, 1, 4, 2, 5}, {4, 7, 8}};
  pdshell::write_vtu(file, x, {}, {}, cells);
  const Vtu v = read_vtu(file);
  EXPECT_EQ(v.attribute("NumberOfCells"), "3");
  EXPECT_EQ(v.values<uint8_t>("Cells", "types"), cells.types);
  EXPECT_EQ(v.values<int64_t>("Cells", "connectivity"), cells.connectivity);
  EXPECT_EQ(v.values<int64_t>("Cells", "offsets"), cells.offsets);

  const fs::path bad = dir.path() / "bad.vtu";
  auto refused = [&](pdshell::VtuCells c, const std::string& what) {
    try {
      pdshell::write_vtu(bad, x, {}, {}, c);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused({{7}, {0, 1, 2}, {3}}, "unknown VTK cell type 7");
  refused({{9}, {0, 1, 2}, {3}}, "does not end its 4 points");
  refused({{5}, {0, 1, 6}, {3}}, "point id 6 out of range");
  refused({{5}, {0, 1, 2, 3}, {3}}, "the connectivity has 4");
  refused({{5, 5}, {0, 1, 2}, {3}}, "2 cell types but 1 cell offsets");
  EXPECT_FALSE(fs::exists(bad));
}

TEST(Io, VtuRejectsSizeMismatchAndWritesNothing) {
  TempDir dir;
  const fs::path file = dir.path() / "bad.vtu";
  const std::vector<std::array<double, 3>> x(3, {0.0, 0.0, 0.0});
  try {
    pdshell::write_vtu(file, x, {{"u", 3, std::vector<double>(8, 0.0)}});
    FAIL() << "expected pdshell::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.vtu"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'u'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(pdshell::write_vtu(file, x, {}, {{"id", {1, 2}}}), Error);
  EXPECT_THROW(pdshell::write_vtu(file, x, {{"a", 1, {1, 2, 3}}, {"a", 1, {1, 2, 3}}}), Error);
  EXPECT_THROW(pdshell::write_vtu(file, x, {{"a", 0, {}}}), Error);
  EXPECT_FALSE(fs::exists(file));
  EXPECT_FALSE(tmp_files_in(dir.path()));
}

TEST(Io, VtuWithNoPointsIsValid) {
  TempDir dir;
  const fs::path file = dir.path() / "empty.vtu";
  pdshell::write_vtu(file, {}, {{"u", 3, {}}});
  const Vtu v = read_vtu(file);
  EXPECT_EQ(v.attribute("NumberOfPoints"), "0");
  EXPECT_EQ(v.attribute("NumberOfCells"), "0");
  EXPECT_EQ(v.find("PointData", "u")->n_blocks, 0u);
  EXPECT_TRUE(v.values<double>("PointData", "u").empty());
}

// result.vtu of a plate: the real points only, the (nx-1)(ny-1) quads joining them (renumbered
// to the written points, the fictitious layer left out) and every array exact.
TEST(Io, ResultVtuOfPlateHasQuadsAndExactArrays) {
  TempDir dir;
  pdshell::PointCloud cloud;
  cloud.materials.push_back({"steel", 200e9, 0.3, 0, 7850});
  pdshell::SurfaceSpec sp;
  sp.name = "plate";
  sp.r = [](double s, double t) { return pdshell::Vec3(s, t, 0.1 * s * t); };
  sp.s1 = 0.4, sp.t1 = 0.3, sp.ns = 4, sp.nt = 3, sp.thickness = 0.01;
  sp.supports = {{"s_min", {0, 1, 2, 3, 4, 5}, false}};  // fictitious layers before point 0
  std::vector<std::pair<pdshell::Index, std::vector<int>>> fixed;
  pdshell::add_surface(cloud, sp, &fixed, nullptr);
  cloud.finalize();
  std::vector<pdshell::Index> real;
  for (pdshell::Index p = 0; p < cloud.n_points(); ++p)
    if (!cloud.fictitious[p]) real.push_back(p);
  ASSERT_EQ(real.size(), 12u);
  ASSERT_GT(cloud.n_points(), 12);
  std::vector<double> q(6 * cloud.n_points()), phi(cloud.n_points());
  for (size_t i = 0; i < q.size(); ++i) q[i] = std::sin(1.0 + double(i)) * 1e-3;
  for (size_t p = 0; p < phi.size(); ++p) phi[p] = double(p) / 7.0;
  const fs::path file = dir.path() / "result.vtu";
  pdshell::write_result_vtu(file, cloud, q, phi, pdshell::Resultants{});

  const Vtu v = read_vtu(file);
  EXPECT_EQ(v.attribute("NumberOfPoints"), "12");
  EXPECT_EQ(v.attribute("NumberOfCells"), "6");
  EXPECT_EQ(v.values<uint8_t>("Cells", "types"), std::vector<uint8_t>(6, 9));  // VTK_QUAD
  const auto conn = v.values<int64_t>("Cells", "connectivity");
  ASSERT_EQ(conn.size(), 24u);
  EXPECT_EQ(v.values<int64_t>("Cells", "offsets"), (std::vector<int64_t>{4, 8, 12, 16, 20, 24}));
  // Written points are the real ones in order, row by row: quad (i, j) joins i + 4 j and its
  // neighbours, counter-clockwise about the normal.
  for (int j = 0, c = 0; j < 2; ++j)
    for (int i = 0; i < 3; ++i, ++c) {
      const std::vector<int64_t> want = {i + 4 * j, i + 1 + 4 * j, i + 1 + 4 * (j + 1),
                                         i + 4 * (j + 1)};
      EXPECT_EQ(std::vector<int64_t>(conn.begin() + 4 * c, conn.begin() + 4 * c + 4), want) << c;
    }
  std::vector<std::string> names;
  for (const auto& a : v.arrays)
    if (a.section == "PointData") names.push_back(a.name);
  EXPECT_EQ(names, (std::vector<std::string>{"displacement", "rotation", "damage", "thickness",
                                             "temperature", "normal", "area", "tangent", "part",
                                             "joint"}));
  const auto pts = v.values<double>("Points", "Points");
  const auto disp = v.values<double>("PointData", "displacement");
  const auto rot = v.values<double>("PointData", "rotation");
  const auto area = v.values<double>("PointData", "area");
  const auto dmg = v.values<double>("PointData", "damage");
  ASSERT_EQ(pts.size(), 36u);
  ASSERT_EQ(disp.size(), 36u);
  ASSERT_EQ(rot.size(), 36u);
  ASSERT_EQ(area.size(), 12u);
  ASSERT_EQ(dmg.size(), 12u);
  double total = 0.0;
  for (size_t m = 0; m < 12; ++m) {
    const pdshell::Index p = real[m];
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(pts[3 * m + a], cloud.x[p][a]);
      EXPECT_EQ(disp[3 * m + a], q[6 * p + a]);
      EXPECT_EQ(rot[3 * m + a], q[6 * p + 3 + a]);
    }
    EXPECT_EQ(area[m], cloud.owner_area[cloud.owner_offset[p]]);
    EXPECT_EQ(dmg[m], phi[p]);
    total += area[m];
  }
  EXPECT_NEAR(total, 0.4 * 0.3, 1e-3 * 0.12);  // the patch's area (slightly curved)
  EXPECT_EQ(v.values<int32_t>("PointData", "part"), std::vector<int32_t>(12, 0));
}

// A closed direction wraps its quads around the seam; a part without cells is written as
// vertices; a lone row of points (no quads) too.
TEST(Io, ResultVtuCellsWrapAndFallBackToVertices) {
  TempDir dir;
  pdshell::PointCloud cloud;
  cloud.materials.push_back({"steel", 200e9, 0.3, 0, 7850});
  pdshell::SurfaceSpec cyl;
  cyl.name = "tube";
  cyl.r = [](double s, double t) { return pdshell::Vec3(t, std::cos(s), std::sin(s)); };
  cyl.s1 = 2 * std::numbers::pi, cyl.ns = 8, cyl.t1 = 1.0, cyl.nt = 3, cyl.closed_s = true;
  cyl.thickness = 0.01;
  pdshell::add_surface(cloud, cyl, nullptr, nullptr);
  pdshell::SurfaceSpec row;
  row.name = "row";
  row.r = [](double s, double t) { return pdshell::Vec3(s, t, 5.0); };
  row.ns = 5, row.nt = 1, row.thickness = 0.01;
  pdshell::add_surface(cloud, row, nullptr, nullptr);
  cloud.add_point(pdshell::Vec3(9, 9, 9), 1, 0, 1e-4, 0.01, pdshell::Vec3::UnitZ(),
                  pdshell::Vec3::UnitX(), false);  // a user point: no cell
  cloud.finalize();
  EXPECT_EQ(cloud.n_cells(), 16);  // 8 around x 2 along
  const fs::path file = dir.path() / "result.vtu";
  pdshell::write_result_vtu(file, cloud, std::vector<double>(6 * cloud.n_points(), 0.0),
                            std::vector<double>(cloud.n_points(), 0.0), pdshell::Resultants{});
  const Vtu v = read_vtu(file);
  EXPECT_EQ(v.attribute("NumberOfPoints"), "30");
  EXPECT_EQ(v.attribute("NumberOfCells"), std::to_string(16 + 5 + 1));
  std::vector<uint8_t> types(16, 9);
  types.resize(22, 1);
  EXPECT_EQ(v.values<uint8_t>("Cells", "types"), types);
  const auto conn = v.values<int64_t>("Cells", "connectivity");
  ASSERT_EQ(conn.size(), 16u * 4 + 6);
  // The seam quad of the first ring joins point 7 to point 0.
  EXPECT_EQ(std::vector<int64_t>(conn.begin() + 28, conn.begin() + 32),
            (std::vector<int64_t>{7, 0, 8, 15}));
  EXPECT_EQ(std::vector<int64_t>(conn.begin() + 64, conn.end()),
            (std::vector<int64_t>{24, 25, 26, 27, 28, 29}));
}

TEST(Io, PvdListsSteps) {
  TempDir dir;
  const fs::path file = dir.path() / "run.pvd";
  pdshell::write_pvd(file, {{0.0, "step_0000.vtu"}, {0.1, "a&b.vtu"}});
  const std::string xml = slurp(file);
  EXPECT_NE(xml.find("type=\"Collection\""), std::string::npos);
  EXPECT_NE(xml.find("timestep=\"0\" group=\"\" part=\"0\" file=\"step_0000.vtu\""),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("timestep=\"0.10000000000000001\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("file=\"a&amp;b.vtu\""), std::string::npos) << xml;
  EXPECT_THROW(pdshell::write_pvd(file, {{std::nan(""), "x.vtu"}}), Error);
}

TEST(Io, CsvRoundTrip) {
  TempDir dir;
  const fs::path file = dir.path() / "points.csv";
  std::vector<double> x, uz, big;
  for (int i = 0; i < 100; ++i) {
    x.push_back(i / 99.0);
    uz.push_back(-1.234567890123456e-4 * std::sin(0.37 * i));
    big.push_back(std::pow(10.0, i % 40 - 20) * (i % 2 ? -1 : 1) / 3.0);
  }
  pdshell::write_csv(file, {"x", "uz", "big"}, {&x, &uz, &big});
  EXPECT_FALSE(tmp_files_in(dir.path()));
  EXPECT_EQ(slurp(file).substr(0, 9), "x,uz,big\n");

  const pdshell::CsvTable t = pdshell::read_csv(file);
  EXPECT_EQ(t.columns, (std::vector<std::string>{"x", "uz", "big"}));
  ASSERT_EQ(t.n_rows(), 100u);
  const std::vector<const std::vector<double>*> want = {&x, &uz, &big};
  for (size_t j = 0; j < want.size(); ++j) {
    const auto& got = t.col(t.columns[j]);
    for (size_t i = 0; i < got.size(); ++i) {
      EXPECT_NEAR(got[i], (*want[j])[i], 1e-11 * std::abs((*want[j])[i]))
          << t.columns[j] << "[" << i << "]";
    }
  }
  EXPECT_TRUE(t.has("uz"));
  EXPECT_FALSE(t.has("uy"));
  EXPECT_THROW(t.col("uy"), Error);
}

TEST(Io, CsvRejectsUnequalColumns) {
  TempDir dir;
  const fs::path file = dir.path() / "bad.csv";
  const std::vector<double> a = {1, 2, 3}, b = {1, 2};
  EXPECT_THROW(pdshell::write_csv(file, {"a", "b"}, {&a, &b}), Error);
  EXPECT_THROW(pdshell::write_csv(file, {"a", "b"}, {&a}), Error);
  EXPECT_THROW(pdshell::write_csv(file, {"a,b"}, {&a}), Error);
  EXPECT_FALSE(fs::exists(file));
}

TEST(Io, CsvReadsForeignFormatting) {
  TempDir dir;
  const fs::path file = dir.path() / "ref.csv";
  spit(file, "\xEF\xBB\xBF# FEA reference\r\n x , y ,uz\r\n0, +1.5 ,-2e-3\r\n\r\n1,2,nan\r\n");
  const auto t = pdshell::read_csv(file);
  ASSERT_EQ(t.n_rows(), 2u);
  EXPECT_EQ(t.col("y")[0], 1.5);
  EXPECT_EQ(t.col("uz")[0], -2e-3);
  EXPECT_TRUE(std::isnan(t.col("uz")[1]));
}

TEST(Io, CsvMalformedNamesFileAndLine) {
  TempDir dir;
  const fs::path file = dir.path() / "broken_ref.csv";
  spit(file, "x,y,uz\n0,0,1\n1,0,abc\n");
  try {
    pdshell::read_csv(file);
    FAIL() << "expected pdshell::Error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("broken_ref.csv"), std::string::npos) << msg;
    EXPECT_NE(msg.find(":3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("abc"), std::string::npos) << msg;
  }
  spit(file, "x,y,uz\n0,0\n");
  try {
    pdshell::read_csv(file);
    FAIL() << "expected pdshell::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("broken_ref.csv:2"), std::string::npos) << e.what();
  }
  spit(file, "");
  EXPECT_THROW(pdshell::read_csv(file), Error);
  EXPECT_THROW(pdshell::read_csv(dir.path() / "missing.csv"), Error);
}

TEST(Io, AtomicWriteIntoMissingDirectoryThrowsAndLeavesNothing) {
  TempDir dir;
  const fs::path missing = dir.path() / "no_such_dir";
  const fs::path file = missing / "out.txt";
  try {
    pdshell::write_file_atomic(file, [](std::ostream& out) { out << "hello\n"; });
    FAIL() << "expected pdshell::Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), file.string());
    EXPECT_EQ(e.reason().rfind("cannot write: ", 0), 0u) << e.reason();
  }
  EXPECT_FALSE(fs::exists(missing));
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(Io, AtomicWriteFailureKeepsOldFile) {
  TempDir dir;
  const fs::path file = dir.path() / "summary.json";
  pdshell::write_file_atomic(file, [](std::ostream& out) { out << "old\n"; });
  EXPECT_THROW(pdshell::write_file_atomic(file,
                                          [](std::ostream& out) {
                                            out << "half";
                                            throw std::runtime_error("simulated failure");
                                          }),
               Error);
  EXPECT_EQ(slurp(file), "old\n");
  // A pdshell::Error from the writer passes through unchanged.
  try {
    pdshell::write_file_atomic(file, [](std::ostream&) { throw Error("case.yaml", "bad"); });
    FAIL() << "expected pdshell::Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "case.yaml");
  }
  EXPECT_EQ(slurp(file), "old\n");
  EXPECT_FALSE(tmp_files_in(dir.path()));
  pdshell::write_file_atomic(file, [](std::ostream& out) { out << "new\n"; });
  EXPECT_EQ(slurp(file), "new\n");
}

TEST(Io, JsonWriterFormatsValues) {
  pdshell::JsonWriter inner;
  inner.add("uz", -1.5e-3);
  pdshell::JsonWriter j;
  j.add("name", "plate \"A\"\n\\").add("n", 2500).add("big", uint64_t{1} << 40);
  j.add("ok", true).add("x", 0.1).add("bad", std::nan("")).add("v", std::vector<double>{1, 2.5});
  j.begin_object("max").add("ux", 1.0).begin_object("empty").end_object().end_object();
  j.add("inner", inner);
  EXPECT_EQ(j.str(),
            "{\n"
            "  \"name\": \"plate \\\"A\\\"\\n\\\\\",\n"
            "  \"n\": 2500,\n"
            "  \"big\": 1099511627776,\n"
            "  \"ok\": true,\n"
            "  \"x\": 0.10000000000000001,\n"
            "  \"bad\": null,\n"
            "  \"v\": [1, 2.5],\n"
            "  \"max\": {\n"
            "    \"ux\": 1,\n"
            "    \"empty\": {}\n"
            "  },\n"
            "  \"inner\": {\n"
            "    \"uz\": -0.0015\n"
            "  }\n"
            "}");
  EXPECT_EQ(pdshell::JsonWriter().str(), "{}");
  EXPECT_EQ(pdshell::JsonWriter::quote(std::string("a\x01", 2)), "\"a\\u0001\"");
  pdshell::JsonWriter open;
  open.begin_object("x");
  EXPECT_THROW(open.str(), Error);
  EXPECT_THROW(pdshell::JsonWriter().end_object(), Error);
}
