// Gmsh MSH import: the reader against hand-made files, the part builder's areas, normals, sets
// and edge lengths against exact values, and every rejection naming file and line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <string>

#include "core/error.hpp"
#include "geometry/gmsh.hpp"
#include "io/gmsh_reader.hpp"
#include "run/case_build.hpp"
#include "test_util.hpp"
#include <map>

#ifndef PDSHELL_SOURCE_DIR
#define PDSHELL_SOURCE_DIR "."
#endif

namespace pdshell {
namespace {

const std::filesystem::path kData = std::filesystem::path(PDSHELL_SOURCE_DIR) / "tests" / "data";
constexpr double kPi = 3.14159265358979323846;

// Writes `text` to a file of its own (ctest may run tests in parallel).
std::filesystem::path write_temp(const std::string& label, const std::string& text) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path p =
      std::filesystem::path(::testing::TempDir()) /
      ("pdshell_gmsh_" + std::string(info->name()) + "_" + label + ".msh");
  std::ofstream(p) << text;
  return p;
}

// 1-based line of the first occurrence of `marker` in `text`.
int line_of(const std::string& text, const std::string& marker) {
  const auto pos = text.find(marker);
  EXPECT_NE(pos, std::string::npos) << marker;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

// The Error thrown by f, or a failure.
template <class F>
Error error_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no pdshell::Error thrown";
  return Error("", "");
}

double sum_of(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

double total_area(const PointCloud& c, const std::vector<Index>& points) {
  double a = 0.0;
  for (Index p : points) a += c.owner_area[p];  // one owner per point, in point order
  return a;
}

GmshPartSpec spec_for(const std::filesystem::path& file, const std::string& name) {
  GmshPartSpec s;
  s.name = name;
  s.file = file;
  s.thickness = 0.01;
  return s;
}

TEST(Gmsh, ReadsRectangleWithGroups) {
  const GmshMesh m = read_gmsh(kData / "rect_4x3_quads.msh");
  ASSERT_EQ(m.nodes.size(), 20u);
  ASSERT_EQ(m.elements.size(), 12u);  // the point and line elements only mark groups
  for (const auto& e : m.elements) {
    EXPECT_EQ(e.type, 3);
    EXPECT_EQ(e.nodes.size(), 4u);
    EXPECT_EQ(e.entity_dim, 2);
    EXPECT_EQ(e.entity_tag, 1);
  }
  EXPECT_EQ(m.elements.front().tag, 9);
  EXPECT_EQ(m.elements.back().tag, 20);
  // Sparse node tags (101 + i + 10 j) map to dense indices in file order.
  EXPECT_EQ(m.nodes[6], Vec3(0.25, 0.25, 0.0));
  EXPECT_EQ(m.physical_dim.at("plate"), 2);
  EXPECT_EQ(m.physical_dim.at("left"), 1);
  EXPECT_EQ(m.physical_dim.at("corner"), 0);
  EXPECT_EQ(m.physical_elements.at("plate").size(), 12u);
  EXPECT_EQ(m.physical_elements.count("left"), 0u);
  ASSERT_EQ(m.physical_nodes.at("left").size(), 4u);
  for (int n : m.physical_nodes.at("left")) EXPECT_EQ(m.nodes[n].x(), 0.0);
  EXPECT_EQ(m.physical_nodes.at("bottom").size(), 5u);
  ASSERT_EQ(m.physical_nodes.at("corner").size(), 1u);
  EXPECT_EQ(m.nodes[m.physical_nodes.at("corner")[0]], Vec3::Zero());
  EXPECT_EQ(m.physical_edges.at("left").size(), 3u);
  EXPECT_EQ(m.physical_edges.at("bottom").size(), 4u);
}

TEST(Gmsh, RectanglePartPointsAreasSetsAndEdges) {
  PointCloud c;
  GmshPartSpec s = spec_for(kData / "rect_4x3_quads.msh", "rect");
  s.horizon_factor = 4.0;
  const Index part = add_gmsh_part(c, s);
  ASSERT_EQ(part, 0);
  ASSERT_EQ(c.n_points(), 12);
  // Squares of side 0.25: the spacing is exactly the side.
  EXPECT_DOUBLE_EQ(c.parts[0].spacing, 0.25);
  EXPECT_DOUBLE_EQ(c.parts[0].delta(), 1.0);
  EXPECT_EQ(c.parts[0].name, "rect");
  EXPECT_NEAR(total_area(c, c.sets.at("rect")), 0.75, 1e-15);
  for (Index p = 0; p < c.n_points(); ++p) {
    EXPECT_NEAR(c.owner_area[p], 0.0625, 1e-16);
    EXPECT_NEAR((c.owner_normal[p] - Vec3::UnitZ()).norm(), 0.0, 1e-15);
    EXPECT_NEAR((c.owner_tangent[p] - Vec3::UnitX()).norm(), 0.0, 1e-15);
    EXPECT_EQ(c.owner_thickness[p], 0.01);
    EXPECT_EQ(c.fictitious[p], 0);
  }
  EXPECT_NEAR((c.x[0] - Vec3(0.125, 0.125, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((c.x[11] - Vec3(0.875, 0.625, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_EQ(c.sets.at("rect").size(), 12u);
  EXPECT_EQ(c.sets.at("rect.plate").size(), 12u);
  EXPECT_TRUE(c.sets.at("rect.fictitious").empty());
  EXPECT_EQ(c.sets.count("rect.corner"), 0u);  // 0D groups make no sets

  const auto& left = c.sets.at("rect.left");
  const auto& left_len = c.edge_lengths.at("rect.left");
  ASSERT_EQ(left.size(), 3u);
  ASSERT_EQ(left_len.size(), 3u);
  for (std::size_t i = 0; i < left.size(); ++i) {
    EXPECT_NEAR(c.x[left[i]].x(), 0.125, 1e-15);
    EXPECT_NEAR(left_len[i], 0.25, 1e-15);
  }
  EXPECT_NEAR(sum_of(left_len), 0.75, 1e-15);
  ASSERT_EQ(c.sets.at("rect.bottom").size(), 4u);
  EXPECT_NEAR(sum_of(c.edge_lengths.at("rect.bottom")), 1.0, 1e-15);
  // A group of two curves: the corner element has an edge on each, and counts both.
  const auto& lb = c.sets.at("rect.left_bottom");
  ASSERT_EQ(lb.size(), 6u);
  EXPECT_EQ(lb[0], 0);
  EXPECT_NEAR(c.edge_lengths.at("rect.left_bottom")[0], 0.5, 1e-15);
  EXPECT_NEAR(sum_of(c.edge_lengths.at("rect.left_bottom")), 1.75, 1e-15);
  c.finalize();
  EXPECT_EQ(c.owner_offset.back(), 12);
}

TEST(Gmsh, ScaleMultipliesCoordinates) {
  PointCloud c;
  GmshPartSpec s = spec_for(kData / "rect_4x3_quads.msh", "rect");
  s.scale = 2.0;
  add_gmsh_part(c, s);
  EXPECT_NEAR(total_area(c, c.sets.at("rect")), 3.0, 1e-14);
  EXPECT_DOUBLE_EQ(c.parts[0].spacing, 0.5);
  EXPECT_NEAR(sum_of(c.edge_lengths.at("rect.left")), 1.5, 1e-15);
  EXPECT_NEAR((c.x[11] - Vec3(1.75, 1.25, 0.0)).norm(), 0.0, 1e-15);
}

TEST(Gmsh, MixedMeshOrientationPropagatesAcrossEdges) {
  const auto file = kData / "mixed_tri_quad.msh";
  const GmshMesh m = read_gmsh(file);
  ASSERT_EQ(m.elements.size(), 8u);
  EXPECT_EQ(m.physical_elements.at("quads").size(), 4u);
  EXPECT_EQ(m.physical_elements.at("tris").size(), 4u);
  EXPECT_EQ(m.physical_elements.at("7").size(), 4u);  // the unnamed group
  // Nodes on the curves, their interior and their bounding points.
  EXPECT_EQ(m.physical_nodes.at("top").size(), 4u);
  EXPECT_EQ(m.physical_nodes.at("right").size(), 3u);

  PointCloud c;
  add_gmsh_part(c, spec_for(file, "m"));
  ASSERT_EQ(c.n_points(), 8);
  EXPECT_NEAR(total_area(c, c.sets.at("m")), 6.0, 1e-14);
  EXPECT_NEAR(c.parts[0].spacing, (4.0 + 4.0 * std::sqrt(0.5)) / 8.0, 1e-15);
  // Elements 8 and 13 are clockwise in the file; the first element (counter-clockwise) wins.
  for (Index p = 0; p < c.n_points(); ++p) {
    EXPECT_NEAR((c.owner_normal[p] - Vec3::UnitZ()).norm(), 0.0, 1e-15) << p;
    EXPECT_NEAR(c.owner_tangent[p].norm(), 1.0, 1e-15);
    EXPECT_NEAR(c.owner_tangent[p].dot(c.owner_normal[p]), 0.0, 1e-15);
  }
  EXPECT_NEAR((c.x[4] - Vec3(8.0 / 3.0, 1.0 / 3.0, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_EQ(c.sets.at("m.7"), c.sets.at("m.tris"));
  // "top" spans two curves (two quads and one triangle); "right" two triangles.
  ASSERT_EQ(c.sets.at("m.top").size(), 3u);
  EXPECT_NEAR(sum_of(c.edge_lengths.at("m.top")), 3.0, 1e-15);
  EXPECT_EQ(c.sets.at("m.top")[2], 7);
  ASSERT_EQ(c.sets.at("m.right").size(), 2u);
  EXPECT_EQ(c.sets.at("m.right")[0], 4);
  EXPECT_EQ(c.sets.at("m.right")[1], 6);
  EXPECT_NEAR(sum_of(c.edge_lengths.at("m.right")), 2.0, 1e-15);
}

TEST(Gmsh, OrientationPointMakesNormalsPointAway) {
  const auto file = kData / "mixed_tri_quad.msh";
  for (double z : {5.0, -5.0}) {
    PointCloud c;
    GmshPartSpec s = spec_for(file, "m");
    s.orientation_point = Vec3(1.0, 1.0, z);
    add_gmsh_part(c, s);
    for (Index p = 0; p < c.n_points(); ++p)
      EXPECT_NEAR((c.owner_normal[p] + std::copysign(1.0, z) * Vec3::UnitZ()).norm(), 0.0, 1e-15)
          << "z = " << z << ", point " << p;
  }
}

TEST(Gmsh, FictitiousGroups) {
  const auto file = kData / "mixed_tri_quad.msh";
  PointCloud c;
  GmshPartSpec s = spec_for(file, "m");
  s.fictitious_groups = {"tris"};
  add_gmsh_part(c, s);
  ASSERT_EQ(c.n_points(), 8);
  EXPECT_EQ(c.sets.at("m"), (std::vector<Index>{0, 1, 2, 3}));
  EXPECT_EQ(c.sets.at("m.fictitious"), (std::vector<Index>{4, 5, 6, 7}));
  EXPECT_EQ(c.sets.at("m.tris"), (std::vector<Index>{4, 5, 6, 7}));
  for (Index p = 0; p < 8; ++p) EXPECT_EQ(c.fictitious[p], p >= 4 ? 1 : 0);
  // Edge sets hold real points only.
  EXPECT_TRUE(c.sets.at("m.right").empty());
  EXPECT_TRUE(c.edge_lengths.at("m.right").empty());
  EXPECT_EQ(c.sets.at("m.top"), (std::vector<Index>{2, 3}));
  EXPECT_NEAR(sum_of(c.edge_lengths.at("m.top")), 2.0, 1e-15);

  PointCloud c2;
  s.fictitious_groups = {"clamp"};
  const Error e = error_of([&] { add_gmsh_part(c2, s); });
  EXPECT_EQ(e.where(), file.string());
  EXPECT_NE(e.reason().find("\"clamp\""), std::string::npos) << e.what();
  EXPECT_NE(e.reason().find("7, quads, tris"), std::string::npos) << e.what();
  s.fictitious_groups = {"top"};
  const Error e1 = error_of([&] { add_gmsh_part(c2, s); });
  EXPECT_NE(e1.reason().find("1D group"), std::string::npos) << e1.what();
}

// The committed mesh of tools/make_cylinder_msh.py --radius 3 --theta 75 90 --length 0.7907
// --n-theta 10 --n-axial 10 --clamp-layers 1.
TEST(Gmsh, CylinderPanel) {
  const auto file = kData / "cylinder_panel_10x10.msh";
  const double R = 3.0, L = 0.7907, dth = (15.0 / 10.0) * kPi / 180.0;
  const double chord = 2.0 * R * std::sin(0.5 * dth), dx = L / 10.0;

  const GmshMesh m = read_gmsh(file);
  ASSERT_EQ(m.elements.size(), 110u);
  // The free edge's nodes: 9 on the curve and its 2 end points.
  ASSERT_EQ(m.physical_nodes.at("free_edge").size(), 11u);
  for (int n : m.physical_nodes.at("free_edge")) {
    EXPECT_NEAR(m.nodes[n].y(), 0.0, 1e-15);
    EXPECT_NEAR(m.nodes[n].z(), R, 1e-15);
  }

  PointCloud c;
  GmshPartSpec s = spec_for(file, "cyl");
  s.fictitious_groups = {"clamp"};
  add_gmsh_part(c, s);
  ASSERT_EQ(c.n_points(), 110);
  EXPECT_EQ(c.sets.at("cyl").size(), 100u);
  EXPECT_EQ(c.sets.at("cyl.shell"), c.sets.at("cyl"));
  EXPECT_EQ(c.sets.at("cyl.clamp"), c.sets.at("cyl.fictitious"));
  EXPECT_EQ(c.sets.at("cyl.fictitious").size(), 10u);
  for (Index p : c.sets.at("cyl.fictitious")) {
    const double th = std::atan2(c.x[p].z(), c.x[p].y());
    EXPECT_NEAR(th, (75.0 - 0.75) * kPi / 180.0, 1e-12);  // one column beyond 75°
  }

  // Flat chord elements: the area is exact for them and below the surface area by ~dθ²/24.
  const double a = total_area(c, c.sets.at("cyl")), surface = R * 15.0 * kPi / 180.0 * L;
  EXPECT_NEAR(a, 10.0 * chord * L, 1e-13);
  EXPECT_NEAR(a / surface, 1.0 - dth * dth / 24.0, 1e-8);
  EXPECT_NEAR(c.parts[0].spacing, std::sqrt(chord * dx), 1e-14);

  // Outward radial normals, tangents along +θ.
  for (Index p = 0; p < c.n_points(); ++p) {
    const Vec3 radial = Vec3(0.0, c.x[p].y(), c.x[p].z()).normalized();
    const Vec3 hoop = Vec3(0.0, -radial.z(), radial.y());
    EXPECT_NEAR((c.owner_normal[p] - radial).norm(), 0.0, 1e-12) << p;
    EXPECT_NEAR((c.owner_tangent[p] - hoop).norm(), 0.0, 1e-12) << p;
  }

  // Edge sets: the free edge and the clamped edge (its real side only) have length L; the
  // panel's end arcs have 10 chords.
  for (const char* g : {"cyl.free_edge", "cyl.clamped_edge"}) {
    ASSERT_EQ(c.sets.at(g).size(), 10u) << g;
    for (double len : c.edge_lengths.at(g)) EXPECT_NEAR(len, dx, 1e-15) << g;
    EXPECT_NEAR(sum_of(c.edge_lengths.at(g)), L, 1e-14) << g;
  }
  for (Index p : c.sets.at("cyl.free_edge"))
    EXPECT_NEAR(std::atan2(c.x[p].z(), c.x[p].y()), (90.0 - 0.75) * kPi / 180.0, 1e-12);
  for (const char* g : {"cyl.end_x0", "cyl.end_xL"}) {
    ASSERT_EQ(c.sets.at(g).size(), 10u) << g;
    EXPECT_NEAR(sum_of(c.edge_lengths.at(g)), 10.0 * chord, 1e-14) << g;
  }

  // A point outside the panel's convex side turns the normals inward; one on the axis keeps
  // them outward.
  for (double r : {0.0, 10.0}) {
    PointCloud ci;
    GmshPartSpec so = s;
    const double th = 82.5 * kPi / 180.0;
    so.orientation_point = Vec3(0.3, r * std::cos(th), r * std::sin(th));
    add_gmsh_part(ci, so);
    const double sign = r > 0.0 ? -1.0 : 1.0;
    for (Index p = 0; p < ci.n_points(); ++p)
      EXPECT_NEAR((ci.owner_normal[p] - sign * c.owner_normal[p]).norm(), 0.0, 1e-15) << r;
  }
}

const char* kSecondOrder = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$Nodes
1 17 1 17
2 1 1 17
1
2
3
4
5
6
7
8
9
10
11
12
13
14
15
16
17
0 0 0 0 0
1 0 0 1 0
1 1 0 1 1
0 1 0 0 1
0.5 0 0.1 0.5 0
1 0.5 0.1 1 0.5
0.5 1 0.1 0.5 1
0 0.5 0.1 0 0.5
0.5 0.5 0.2 0.5 0.5
2 0 0 2 0
1.5 0 0.1 1.5 0
1.5 0.5 0.1 1.5 0.5
1 2 0 1 2
0 2 0 0 2
1 1.5 0.1 1 1.5
0.5 2 0.1 0.5 2
0 1.5 0.1 0 1.5
$EndNodes
$Elements
3 3 1 3
2 1 10 1
1 1 2 3 4 5 6 7 8 9
2 1 9 1
2 2 10 3 11 12 6
2 1 16 1
3 4 3 13 14 7 15 16 17
$EndElements
)";

TEST(Gmsh, SecondOrderElementsUseTheirCorners) {
  const auto file = write_temp("p2", kSecondOrder);
  const GmshMesh m = read_gmsh(file);
  ASSERT_EQ(m.elements.size(), 3u);
  EXPECT_EQ(m.elements[0].nodes.size(), 9u);
  EXPECT_EQ(m.elements[1].nodes.size(), 6u);
  EXPECT_EQ(m.elements[2].nodes.size(), 8u);
  EXPECT_TRUE(m.physical_elements.empty());

  PointCloud c;
  add_gmsh_part(c, spec_for(file, "p2"));
  ASSERT_EQ(c.n_points(), 3);
  const double areas[] = {1.0, 0.5, 1.0};
  const Vec3 centres[] = {{0.5, 0.5, 0.0}, {4.0 / 3.0, 1.0 / 3.0, 0.0}, {0.5, 1.5, 0.0}};
  for (Index p = 0; p < 3; ++p) {
    EXPECT_NEAR(c.owner_area[p], areas[p], 1e-15);
    EXPECT_NEAR((c.x[p] - centres[p]).norm(), 0.0, 1e-15);
    EXPECT_NEAR((c.owner_normal[p] - Vec3::UnitZ()).norm(), 0.0, 1e-15);
  }
}

const char* kVersion40 = R"($MeshFormat
4 0 8
$EndMeshFormat
$PhysicalNames
2
1 5 "bottom"
2 6 "sheet"
$EndPhysicalNames
$Entities
0 1 1 0
1 0 0 0 2 0 0 1 5 0
3 0 0 0 2 1 0 1 6 0
$EndEntities
$Nodes
2 6
1 1 1 3
1 0 0 0 0
2 1 0 0 0.5
3 2 0 0 1
3 2 0 3
4 0 1 0
5 1 1 0
6 2 1 0
$EndNodes
$Elements
2 4
1 1 1 2
1 1 2
2 2 3
3 2 3 2
3 1 2 5 4
4 2 3 6 5
$EndElements
)";

TEST(Gmsh, ReadsVersion40) {
  const auto file = write_temp("v40", kVersion40);
  const GmshMesh m = read_gmsh(file);
  ASSERT_EQ(m.nodes.size(), 6u);
  EXPECT_EQ(m.nodes[1], Vec3(1.0, 0.0, 0.0));  // the parametric u is skipped
  ASSERT_EQ(m.elements.size(), 2u);
  EXPECT_EQ(m.elements[1].tag, 4);
  EXPECT_EQ(m.elements[1].entity_tag, 3);
  EXPECT_EQ(m.physical_elements.at("sheet"), (std::vector<int>{0, 1}));
  EXPECT_EQ(m.physical_nodes.at("bottom"), (std::vector<int>{0, 1, 2}));

  PointCloud c;
  add_gmsh_part(c, spec_for(file, "s"));
  EXPECT_EQ(c.sets.at("s.sheet").size(), 2u);
  EXPECT_EQ(c.sets.at("s.bottom").size(), 2u);
  EXPECT_NEAR(sum_of(c.edge_lengths.at("s.bottom")), 2.0, 1e-15);
}

// A curve group without line elements: its edges are found from its nodes.
const char* kNoLineElements = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$PhysicalNames
2
1 1 "left"
2 2 "sheet"
$EndPhysicalNames
$Entities
2 1 1 0
1 0 0 0 0
2 0 1 0 0
1 0 0 0 0 1 0 1 1 2 1 -2
1 0 0 0 2 1 0 1 2 0
$EndEntities
$Nodes
3 6 1 6
0 1 0 1
1
0 0 0
0 2 0 1
4
0 1 0
2 1 0 4
2
3
5
6
1 0 0
2 0 0
1 1 0
2 1 0
$EndNodes
$Elements
1 2 1 2
2 1 3 2
1 1 2 5 4
2 2 3 6 5
$EndElements
)";

TEST(Gmsh, CurveWithoutLineElementsUsesItsNodes) {
  const auto file = write_temp("nolines", kNoLineElements);
  const GmshMesh m = read_gmsh(file);
  EXPECT_TRUE(m.physical_edges.at("left").empty());
  EXPECT_EQ(m.physical_nodes.at("left"), (std::vector<int>{0, 1}));  // the bounding points
  PointCloud c;
  add_gmsh_part(c, spec_for(file, "s"));
  EXPECT_EQ(c.sets.at("s.left"), (std::vector<Index>{0}));
  EXPECT_EQ(c.edge_lengths.at("s.left"), (std::vector<double>{1.0}));
}

TEST(Gmsh, RejectsOtherVersionsAndBinary) {
  const std::string v3 = "$MeshFormat\n3.0 0 8\n$EndMeshFormat\n$Nodes\n1\n1 0 0 0\n$EndNodes\n";
  const auto f3 = write_temp("v3", v3);
  const Error e3 = error_of([&] { read_gmsh(f3); });
  EXPECT_EQ(e3.where(), f3.string() + ":2");
  EXPECT_NE(e3.reason().find("version 3.0 is not supported"), std::string::npos) << e3.what();
  EXPECT_NE(e3.reason().find("4.1"), std::string::npos) << e3.what();

  for (const char* version : {"4.1", "2.2"}) {
    const std::string bin =
        std::string("$MeshFormat\n") + version + " 1 8\n" + std::string("\x01\x00\x00\x00", 4) +
        "\n$EndMeshFormat\n";
    const auto fb = write_temp(std::string("bin") + version, bin);
    const Error eb = error_of([&] { read_gmsh(fb); });
    EXPECT_EQ(eb.where(), fb.string() + ":2") << version;
    EXPECT_NE(eb.reason().find("binary"), std::string::npos) << eb.what();
  }
}

void expect_same_mesh(const GmshMesh& a, const GmshMesh& b) {
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_EQ(a.node_tags, b.node_tags);
  ASSERT_EQ(a.elements.size(), b.elements.size());
  for (std::size_t e = 0; e < a.elements.size(); ++e) {
    EXPECT_EQ(a.elements[e].type, b.elements[e].type) << e;
    EXPECT_EQ(a.elements[e].tag, b.elements[e].tag) << e;
    EXPECT_EQ(a.elements[e].nodes, b.elements[e].nodes) << e;
    EXPECT_EQ(a.elements[e].entity_dim, b.elements[e].entity_dim) << e;
    EXPECT_EQ(a.elements[e].entity_tag, b.elements[e].entity_tag) << e;
  }
  EXPECT_EQ(a.physical_elements, b.physical_elements);
  EXPECT_EQ(a.physical_nodes, b.physical_nodes);
  EXPECT_EQ(a.physical_edges, b.physical_edges);
  EXPECT_EQ(a.physical_dim, b.physical_dim);
}

void expect_same_points(const PointCloud& a, const PointCloud& b) {
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.fictitious, b.fictitious);
  EXPECT_EQ(a.owner_point, b.owner_point);
  EXPECT_EQ(a.owner_part, b.owner_part);
  EXPECT_EQ(a.owner_area, b.owner_area);
  EXPECT_EQ(a.owner_normal, b.owner_normal);
  EXPECT_EQ(a.owner_tangent, b.owner_tangent);
  EXPECT_EQ(a.sets, b.sets);
  EXPECT_EQ(a.edge_lengths, b.edge_lengths);
  ASSERT_EQ(a.parts.size(), b.parts.size());
  for (std::size_t k = 0; k < a.parts.size(); ++k)
    EXPECT_EQ(a.parts[k].spacing, b.parts[k].spacing);
}

// The rectangle as Gmsh writes it in MSH 2.2 (its line elements twice: once per group).
TEST(Gmsh, Version22MatchesVersion41) {
  const auto f41 = kData / "rect_4x3_quads.msh", f22 = kData / "rect_4x3_quads_v22.msh";
  const GmshMesh a = read_gmsh(f41), b = read_gmsh(f22);
  expect_same_mesh(a, b);
  EXPECT_EQ(b.node_tags.front(), 101);
  EXPECT_EQ(b.node_tags.back(), 135);
  EXPECT_EQ(b.physical_edges.at("left_bottom").size(), 7u);

  PointCloud ca, cb;
  GmshPartSpec sa = spec_for(f41, "rect"), sb = spec_for(f22, "rect");
  add_gmsh_part(ca, sa);
  add_gmsh_part(cb, sb);
  ASSERT_EQ(cb.n_points(), 12);
  expect_same_points(ca, cb);

  PointCloud na, nb;
  GmshNodeMeshSpec ns;
  ns.default_part.thickness = 0.01;
  ns.file = f41;
  add_gmsh_nodes(na, ns);
  ns.file = f22;
  add_gmsh_nodes(nb, ns);
  ASSERT_EQ(nb.n_points(), 20);
  expect_same_points(na, nb);
}

// MSH 2.2 details: an element in two groups is written twice (here with its own tag each, as
// older Gmsh numbers them), a group without a name is "<tag>", partition tags are skipped.
const char* kVersion22 = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
2
1 1 "edge"
2 2 "sheet"
$EndPhysicalNames
$Nodes
4
1 0 0 0
2 1 0 0
3 1 1 0
4 0 1 0
$EndNodes
$Elements
5
1 1 2 1 1 1 2
2 2 2 2 6 1 2 3
3 2 2 7 6 1 2 3
4 2 4 2 6 1 -2 1 3 4
5 2 2 0 6 3 4 1
$EndElements
)";

TEST(Gmsh, Version22GroupsPerElement) {
  const auto file = write_temp("v22", kVersion22);
  const GmshMesh m = read_gmsh(file);
  ASSERT_EQ(m.elements.size(), 3u);  // element 3 is element 2 again (group 7)
  EXPECT_EQ(m.elements[0].tag, 2);
  EXPECT_EQ(m.elements[1].tag, 4);
  EXPECT_EQ(m.elements[2].tag, 5);
  EXPECT_EQ(m.elements[1].nodes, (std::vector<int>{0, 2, 3}));
  EXPECT_EQ(m.elements[0].entity_tag, 6);
  EXPECT_EQ(m.physical_elements.at("sheet"), (std::vector<int>{0, 1}));
  EXPECT_EQ(m.physical_elements.at("7"), (std::vector<int>{0}));
  EXPECT_EQ(m.physical_dim.at("edge"), 1);
  EXPECT_EQ(m.physical_nodes.at("edge"), (std::vector<int>{0, 1}));
  EXPECT_EQ(m.node_tags, (std::vector<long long>{1, 2, 3, 4}));
}

// A malformed file made from a good one by one edit: replace `from` by `to`; the message must
// name the line holding `marker` (in the edited file) and contain `reason`.
struct EditCase {
  const char* label;
  std::string from, to, marker, reason;
};

void expect_error_at_line(const std::string& good, const EditCase& k) {
  std::string text = good;
  const auto pos = text.find(k.from);
  ASSERT_NE(pos, std::string::npos) << k.label;
  text.replace(pos, k.from.size(), k.to);
  const auto file = write_temp(k.label, text);
  const Error e = error_of([&] { read_gmsh(file); });
  EXPECT_EQ(e.where(), file.string() + ":" + std::to_string(line_of(text, k.marker)))
      << k.label << ": " << e.what();
  EXPECT_NE(e.reason().find(k.reason), std::string::npos) << k.label << ": " << e.what();
}

TEST(Gmsh, MalformedVersion22NamesFileAndLine) {
  const std::string good = kVersion22;
  const std::vector<EditCase> cases = {
      {"coord", "3 1 1 0\n", "3 1 x 0\n", "3 1 x 0", "expected a finite number"},
      {"node_tag", "5 2 2 0 6 3 4 1", "5 2 2 0 6 3 4 9", "5 2 2 0 6 3 4 9", "refers to node 9"},
      {"dup_node", "4 0 1 0", "3 0 1 0", "3 0 1 0", "duplicate node tag 3"},
      {"bad_tag", "4 0 1 0", "0 0 1 0", "0 0 1 0", "invalid node tag 0"},
      {"count", "$Nodes\n4", "$Nodes\n5", "$EndNodes", "expected an integer (node tag)"},
      {"el_count", "$Elements\n5", "$Elements\n4", "5 2 2 0 6", "expected $EndElements"},
      {"type", "5 2 2 0 6", "5 21 2 0 6", "5 21 2 0 6", "element type 21 is not supported"},
      {"volume", "5 2 2 0 6 3 4 1", "5 4 2 0 6 3 4 1 2", "5 4 2 0 6", "volume elements"},
      {"ntags", "5 2 2 0 6", "5 2 x 0 6", "5 2 x 0 6", "expected an integer"},
      {"entities", "$Nodes\n", "$Entities\n0 0 0 0\n$EndEntities\n$Nodes\n", "$Entities",
       "MSH 2 file"},
      {"end", "$EndNodes", "$EndNode", "$EndNode", "expected $EndNodes"},
      {"quote", "2 2 \"sheet\"", "2 2 sheet", "2 2 sheet", "expected a quoted"},
  };
  for (const EditCase& k : cases) expect_error_at_line(good, k);
}

// Each case: a file made from kNoLineElements with one edit (EditCase).
TEST(Gmsh, MalformedFilesNameFileAndLine) {
  const std::string good = kNoLineElements;
  const std::vector<EditCase> cases = {
      {"coord", "2 0 0\n", "2 abc 0\n", "2 abc 0", "expected a finite number"},
      {"nan", "2 0 0\n", "2 nan 0\n", "2 nan 0", "expected a finite number"},
      {"node_tag", "2 2 3 6 5", "2 2 3 6 7", "2 2 3 6 7", "refers to node 7"},
      {"dup_node", "5\n6\n1 0 0", "5\n5\n1 0 0", "5\n1 0 0", "duplicate node tag 5"},
      {"count", "3 6 1 6", "3 7 1 6", "3 7 1 6", "the $Nodes header 7"},
      {"el_count", "1 2 1 2", "1 3 1 2", "1 3 1 2", "the $Elements header 3"},
      {"end", "$EndNodes", "$EndNode", "$EndNode", "expected $EndNodes"},
      {"type", "2 1 3 2\n", "2 1 21 2\n", "2 1 21 2", "element type 21 is not supported"},
      {"volume", "2 1 3 2\n", "3 1 4 2\n", "3 1 4 2", "volume elements"},
      {"dim", "2 1 3 2\n", "1 1 3 2\n", "1 1 3 2", "is 2D, but its block is on a 1D entity"},
      {"quote", "1 1 \"left\"", "1 1 left", "1 1 left", "expected a quoted"},
      {"section", "$Nodes\n", "Nodes\n", "Nodes\n", "expected a section name"},
      {"partitioned", "$Entities\n", "$PartitionedEntities\n", "$PartitionedEntities",
       "partitioned"},
      {"order", "$Nodes\n3 6 1 6", "$Elements\n1 2 1 2\n$EndElements\n$Nodes\n3 6 1 6", "$Elements",
       "$Elements comes before $Nodes"},
      {"not_msh", "$MeshFormat", "$MeshFormt", "$MeshFormt", "not a Gmsh MSH file"},
      {"v3", "4.1 0 8", "3.0 0 8", "3.0 0 8", "version 3.0 is not supported"},
  };
  for (const EditCase& k : cases) expect_error_at_line(good, k);

  // Truncated inside $Nodes: the message names the last line and what was expected.
  const std::string cut = good.substr(0, good.find("1 1 0\n2 1 0\n"));
  const auto fc = write_temp("cut", cut);
  const Error ec = error_of([&] { read_gmsh(fc); });
  EXPECT_NE(ec.reason().find("unexpected end of file"), std::string::npos) << ec.what();
  EXPECT_EQ(ec.where().rfind(fc.string() + ":", 0), 0u) << ec.what();

  // Whole-file problems name the file.
  const auto fn = write_temp("no_nodes", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n");
  const Error en = error_of([&] { read_gmsh(fn); });
  EXPECT_EQ(en.where(), fn.string());
  EXPECT_NE(en.reason().find("no $Nodes section"), std::string::npos) << en.what();
  const auto missing = std::filesystem::path(::testing::TempDir()) / "pdshell_no_such_mesh.msh";
  const Error em = error_of([&] { read_gmsh(missing); });
  EXPECT_EQ(em.where(), missing.string());
  EXPECT_NE(em.reason().find("cannot open"), std::string::npos) << em.what();
}

TEST(Gmsh, RejectsZeroAreaElementByTag) {
  std::string text = kNoLineElements;
  text.replace(text.find("2 2 3 6 5"), 9, "42 2 3 3 2");  // collapsed to a segment
  PointCloud c;
  const auto file = write_temp("zero", text);
  const Error e = error_of([&] { add_gmsh_part(c, spec_for(file, "s")); });
  EXPECT_EQ(e.where(), file.string());
  EXPECT_NE(e.reason().find("element 42 has zero area"), std::string::npos) << e.what();
}

// A Moebius strip of 6 quads has no consistent orientation; the untwisted ring has.
std::string strip_msh(bool twist) {
  const int n = 6;
  std::string tags, xyz, elems;
  char buf[96];
  for (int k = 0; k < n; ++k)
    for (int side = 0; side < 2; ++side) {
      const double th = 2.0 * kPi * k / n, s = side == 0 ? 0.5 : -0.5;
      const double tw = twist ? th / 2 : 0.0;
      std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", (2.0 + s * std::cos(tw)) * std::cos(th),
                    (2.0 + s * std::cos(tw)) * std::sin(th), s * std::sin(tw));
      tags += std::to_string(1 + 2 * k + side) + "\n";
      xyz += buf;
    }
  auto a = [](int k) { return std::to_string(1 + 2 * k); };
  auto b = [](int k) { return std::to_string(2 + 2 * k); };
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    const bool flipped = twist && k1 == 0;  // half a turn: the far side comes back swapped
    elems += std::to_string(k + 1) + " " + a(k) + " " + (flipped ? b(k1) : a(k1)) + " " +
             (flipped ? a(k1) : b(k1)) + " " + b(k) + "\n";
  }
  return "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 12 1 12\n2 1 0 12\n" + tags + xyz +
         "$EndNodes\n$Elements\n1 6 1 6\n2 1 3 6\n" + elems + "$EndElements\n";
}

TEST(Gmsh, RejectsNonOrientableSurface) {
  PointCloud c;
  const auto file = write_temp("moebius", strip_msh(true));
  const Error e = error_of([&] { add_gmsh_part(c, spec_for(file, "s")); });
  EXPECT_EQ(e.where(), file.string());
  EXPECT_NE(e.reason().find("not orientable"), std::string::npos) << e.what();

  PointCloud cr;
  add_gmsh_part(cr, spec_for(write_temp("ring", strip_msh(false)), "s"));
  ASSERT_EQ(cr.n_points(), 6);
  for (Index p = 1; p < 6; ++p)  // a flat annulus: all normals the same
    EXPECT_NEAR((cr.owner_normal[p] - cr.owner_normal[0]).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace pdshell

namespace pdshell {
namespace {

// Issue 3 (d): the committed Gmsh mesh of a curved panel (20 × 20 quads, 4 clamp element columns,
// one material point per element) solves like the generator's panel with the same points up to
// the chord-vs-arc discretisation (element centroids lie R(1 − cos(Δθ/2)) inside the arc). Both
// use the same horizon spacing (the mesh's automatic one is sqrt(area), the generator's the
// larger cell side: 0.3% apart here, which alone changes the stiffness ∝ 1/δ³ by 1%).
// A mesh's clamped group is fixed layers; the generator's panel gets fixed layers too (its
// `clamped` edge would be mirrored layers in the corrected formulation).
TEST(GmshCase, CurvedPanelMatchesGenerator) {
  const std::string mat = "material: {E: 200.0e9, nu: 0.27}\n";
  const std::string mesh = mat +
      "shell:\n  geometry: {type: mesh, file: " + std::string(PDSHELL_SOURCE_DIR) +
      "/tests/data/cylinder_panel_20x20_clamp4.msh, clamped_groups: [clamp], "
      "orientation_point: [0.4, 0, 0]}\n  thickness: 0.1\n  horizon_spacing: 0.0394\n"
      "loads:\n  - {type: edge_load, edge: free_edge, force_per_length: [0, 0, -1.0e7]}\n";
  const std::string gen = mat +
      "shell:\n  geometry: {type: cylinder_panel, radius: 3.0, angle: [75, 90], length: 0.7907, "
      "n_axial: 20, n_hoop: 20}\n  thickness: 0.1\n  horizon_spacing: 0.0394\n"
      "  supports: [{edge: angle_min, dofs: [ux, uy, uz, rx, ry, rz]}]\n"
      "loads:\n  - {type: edge_load, edge: angle_max, force_per_length: [0, 0, -1.0e7]}\n";
  auto a = test::build(mesh), b = test::build(gen);
  ASSERT_EQ(a.model.n_points(), b.model.n_points());
  SolverSettings s;
  s.progress_interval_s = 0;
  const SolveResult ra = solve_implicit(a.problem(), s, nullptr);
  const SolveResult rb = solve_implicit(b.problem(), s, nullptr);
  // Match points by position (angle and x), compare every DOF over the material points.
  auto key = [](const Vec3& x) {
    return std::make_pair(std::lround(x[0] * 1e4), std::lround(std::atan2(x[2], x[1]) * 1e5));
  };
  std::map<std::pair<long, long>, Index> index_b;
  for (Index p = 0; p < b.model.n_points(); ++p) index_b[key(b.model.cloud().x[p])] = p;
  double err[6] = {0}, mag[6] = {0};
  int matched = 0;
  for (Index p = 0; p < a.model.n_points(); ++p) {
    if (a.model.cloud().fictitious[p]) continue;
    auto it = index_b.find(key(a.model.cloud().x[p]));
    ASSERT_NE(it, index_b.end()) << "no generator point at the mesh point " << p;
    ++matched;
    for (int d = 0; d < 6; ++d) {
      err[d] += std::pow(ra.q[6 * p + d] - rb.q[6 * it->second + d], 2);
      mag[d] += std::pow(rb.q[6 * it->second + d], 2);
    }
  }
  EXPECT_EQ(matched, 400);
  for (int d = 0; d < 6; ++d) {
    const double e = std::sqrt(err[d] / mag[d]);
    std::printf("[ gmsh     ] %s relative L2 difference mesh vs generator %.2e\n", kDofNames[d], e);
    EXPECT_LT(e, 1e-3) << kDofNames[d];
  }
}

}  // namespace
}  // namespace pdshell

namespace pdshell {
namespace {

// ---- Per-node import (add_gmsh_nodes, `points: nodes`) ----

double owner_area_sum(const PointCloud& c, Index part) {
  double a = 0.0;
  for (Index o = 0; o < c.n_owners(); ++o)
    if (c.owner_part[o] == part) a += c.owner_area[o];
  return a;
}

const std::filesystem::path kTJunction = kData / "t_junction.msh";

GmshNodeMeshSpec t_junction_spec() {
  GmshNodeMeshSpec s;
  s.file = kTJunction;
  s.parts = {GmshNodePartSpec{"flange", {"flange"}, 0.02, 0},
             GmshNodePartSpec{"web", {"web"}, 0.01, 0}};
  return s;
}

TEST(GmshNodes, RectangleOnePointPerNode) {
  const auto file = kData / "rect_4x3_quads.msh";
  const GmshMesh m = read_gmsh(file);
  PointCloud c;
  GmshNodeMeshSpec s;
  s.file = file;
  s.default_part.thickness = 0.01;
  const auto parts = add_gmsh_nodes(c, s);
  ASSERT_EQ(parts, (std::vector<Index>{0}));
  EXPECT_EQ(c.parts[0].name, "mesh");
  EXPECT_DOUBLE_EQ(c.parts[0].spacing, 0.25);
  ASSERT_EQ(c.n_points(), static_cast<Index>(m.nodes.size()));
  ASSERT_EQ(c.n_owners(), c.n_points());
  EXPECT_NEAR(owner_area_sum(c, 0), 0.75, 1e-15);
  for (Index p = 0; p < c.n_points(); ++p) {
    EXPECT_NEAR((c.owner_normal[p] - Vec3::UnitZ()).norm(), 0.0, 1e-15);
    EXPECT_NEAR(c.owner_tangent[p].norm(), 1.0, 1e-15);
    EXPECT_NEAR(c.owner_tangent[p].dot(c.owner_normal[p]), 0.0, 1e-15);
    EXPECT_EQ(c.fictitious[p], 0);
    EXPECT_EQ(c.owner_thickness[p], 0.01);
    // Tributary areas: a quarter of each adjacent square of side 0.25.
    const Vec3& x = c.x[p];
    const int edges = (x.x() == 0.0 || x.x() == 1.0) + (x.y() == 0.0 || x.y() == 0.75);
    EXPECT_NEAR(c.owner_area[p], 0.0625 / (1 << edges), 1e-16) << p;
  }
  EXPECT_EQ(c.sets.at("mesh").size(), 20u);
  EXPECT_EQ(c.sets.at("mesh.plate").size(), 20u);
  EXPECT_TRUE(c.sets.at("mesh.fictitious").empty());
  // Curves: every node on them, half of each adjacent segment.
  for (const char* g : {"left", "mesh.left"}) {
    ASSERT_EQ(c.sets.at(g).size(), 4u) << g;
    const auto& len = c.edge_lengths.at(g);
    EXPECT_NEAR(sum_of(len), 0.75, 1e-15) << g;
    EXPECT_NEAR(*std::min_element(len.begin(), len.end()), 0.125, 1e-15) << g;
    EXPECT_NEAR(*std::max_element(len.begin(), len.end()), 0.25, 1e-15) << g;
    for (Index p : c.sets.at(g)) EXPECT_EQ(c.x[p].x(), 0.0);
  }
  EXPECT_NEAR(sum_of(c.edge_lengths.at("bottom")), 1.0, 1e-15);
  EXPECT_EQ(c.sets.at("left_bottom").size(), 8u);  // the corner once
  EXPECT_NEAR(sum_of(c.edge_lengths.at("left_bottom")), 1.75, 1e-15);
  c.finalize();
  // Output cells: the 4 x 3 quads on the nodes, counter-clockwise about the normal +z.
  ASSERT_EQ(c.n_cells(), 12);
  for (Index k = 0; k < c.n_cells(); ++k) {
    EXPECT_EQ(c.cell_type[k], 9);
    EXPECT_EQ(c.cell_part[k], 0);
    ASSERT_EQ(c.cell_offset[k + 1] - c.cell_offset[k], 4);
    const Index* q = &c.cell_points[c.cell_offset[k]];
    const Vec3 n = (c.x[q[2]] - c.x[q[0]]).cross(c.x[q[3]] - c.x[q[1]]);
    EXPECT_NEAR(n.z(), 2 * 0.0625, 1e-15) << k;  // |d1 x d2| = 2 x the square's area
  }
}

TEST(GmshNodes, CylinderPanelAreasNormalsAndClampedNodes) {
  const auto file = kData / "cylinder_panel_10x10.msh";
  const GmshMesh m = read_gmsh(file);
  // The per-element import's total area (every element) is the mesh area.
  PointCloud ce;
  GmshPartSpec se = spec_for(file, "cyl");
  add_gmsh_part(ce, se);
  const double mesh_area = owner_area_sum(ce, 0);

  PointCloud c;
  GmshNodeMeshSpec s;
  s.file = file;
  s.default_part = GmshNodePartSpec{"cyl", {}, 0.01, 0};
  s.clamped_groups = {"clamp"};
  add_gmsh_nodes(c, s);
  ASSERT_EQ(c.n_points(), static_cast<Index>(m.nodes.size()));
  EXPECT_NEAR(owner_area_sum(c, 0), mesh_area, 1e-14);
  EXPECT_NEAR(c.parts[0].spacing, ce.parts[0].spacing, 1e-15);
  // One clamp column of elements: its outer node column (11 nodes) is fictitious.
  ASSERT_EQ(c.sets.at("cyl.fictitious").size(), 11u);
  EXPECT_EQ(c.sets.at("cyl").size(), m.nodes.size() - 11);
  EXPECT_EQ(c.sets.at("cyl.clamp").size(), 22u);  // both node columns of the clamp elements
  const double dth = 1.5 * kPi / 180.0;
  for (Index p = 0; p < c.n_points(); ++p) {
    EXPECT_NEAR(c.owner_normal[p].norm(), 1.0, 1e-15);
    const Vec3 radial = Vec3(0.0, c.x[p].y(), c.x[p].z()).normalized();
    EXPECT_GT(c.owner_normal[p].dot(radial), std::cos(0.5 * dth) - 1e-12) << p;  // outward
    EXPECT_NEAR(c.owner_tangent[p].dot(c.owner_normal[p]), 0.0, 1e-14);
  }
  for (Index p : c.sets.at("cyl.fictitious")) {
    EXPECT_EQ(c.fictitious[p], 1);
    EXPECT_NEAR(std::atan2(c.x[p].z(), c.x[p].y()), (75.0 - 1.5) * kPi / 180.0, 1e-12);
  }
  // Cells: every element but the clamp column's (a fictitious corner each), normals outward.
  EXPECT_EQ(c.n_cells(), static_cast<Index>(m.elements.size()) - 10);
  for (Index k = 0; k < c.n_cells(); ++k) {
    const Index* q = &c.cell_points[c.cell_offset[k]];
    for (Index i = c.cell_offset[k]; i < c.cell_offset[k + 1]; ++i)
      EXPECT_EQ(c.fictitious[c.cell_points[i]], 0);
    const Vec3 n = c.cell_type[k] == 9 ? (c.x[q[2]] - c.x[q[0]]).cross(c.x[q[3]] - c.x[q[1]])
                                       : (c.x[q[1]] - c.x[q[0]]).cross(c.x[q[2]] - c.x[q[0]]);
    EXPECT_GT(n.dot(Vec3(0.0, c.x[q[0]].y(), c.x[q[0]].z())), 0.0) << k;
  }
  // The free edge: 11 nodes along x, total length L.
  ASSERT_EQ(c.sets.at("free_edge").size(), 11u);
  EXPECT_NEAR(sum_of(c.edge_lengths.at("free_edge")), 0.7907, 1e-14);
}

TEST(GmshNodes, TJunctionJointPoints) {
  PointCloud c;
  const auto parts = add_gmsh_nodes(c, t_junction_spec());
  ASSERT_EQ(parts, (std::vector<Index>{0, 1}));
  ASSERT_EQ(c.n_points(), 35);  // 25 + 15 nodes, 5 shared
  EXPECT_EQ(c.n_owners(), 40);
  c.finalize();
  int joints = 0;
  for (Index p = 0; p < c.n_points(); ++p) {
    const Index n_own = c.owner_offset[p + 1] - c.owner_offset[p];
    if (n_own < 2) continue;
    ++joints;
    EXPECT_EQ(n_own, 2);
    EXPECT_NEAR(c.x[p].y(), 0.5, 1e-15);
    EXPECT_EQ(c.x[p].z(), 0.0);
    EXPECT_EQ(c.owner_part[c.owner_offset[p]], 0);
    EXPECT_EQ(c.owner_part[c.owner_offset[p] + 1], 1);
  }
  EXPECT_EQ(joints, 5);
  // The flange's far half is written clockwise: its normals are turned to the near half's.
  const Vec3 plane_normal[2] = {Vec3::UnitZ(), -Vec3::UnitY()};
  const double thickness[2] = {0.02, 0.01};
  for (Index o = 0; o < c.n_owners(); ++o) {
    const Index k = c.owner_part[o];
    EXPECT_NEAR((c.owner_normal[o] - plane_normal[k]).norm(), 0.0, 1e-15) << o;
    EXPECT_NEAR(c.owner_tangent[o].norm(), 1.0, 1e-15);
    EXPECT_NEAR(c.owner_tangent[o].dot(c.owner_normal[o]), 0.0, 1e-15);
    EXPECT_EQ(c.owner_thickness[o], thickness[k]);
  }
  EXPECT_NEAR(owner_area_sum(c, 0), 1.0, 1e-15);
  EXPECT_NEAR(owner_area_sum(c, 1), 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(c.parts[0].spacing, 0.25);
  EXPECT_DOUBLE_EQ(c.parts[1].spacing, 0.25);
  EXPECT_EQ(c.sets.at("flange").size(), 25u);
  EXPECT_EQ(c.sets.at("web").size(), 15u);
  EXPECT_EQ(c.sets.at("flange.flange").size(), 25u);
  EXPECT_EQ(c.sets.at("web.web").size(), 15u);
  EXPECT_EQ(c.sets.count("flange.web"), 0u);
  // The junction curve is in both parts and part-independent, each with its full length.
  for (const char* g : {"junction", "flange.junction", "web.junction"}) {
    ASSERT_EQ(c.sets.at(g).size(), 5u) << g;
    EXPECT_NEAR(sum_of(c.edge_lengths.at(g)), 1.0, 1e-15) << g;
  }
  EXPECT_EQ(c.sets.at("junction"), c.sets.at("web.junction"));
  EXPECT_NEAR(sum_of(c.edge_lengths.at("web.web_top")), 1.0, 1e-15);
  EXPECT_EQ(c.sets.count("flange.web_top"), 0u);
  EXPECT_EQ(c.sets.count("web.flange_edge"), 0u);
  EXPECT_EQ(c.sets.at("flange_edge"), c.sets.at("flange.flange_edge"));
}

TEST(GmshNodes, Rejections) {
  {
    GmshNodeMeshSpec s = t_junction_spec();
    s.parts[0].groups = {"flange", "web"};
    PointCloud c;
    const Error e = error_of([&] { add_gmsh_nodes(c, s); });
    EXPECT_EQ(e.where(), kTJunction.string());
    EXPECT_NE(e.reason().find("is in both parts \"flange\" and \"web\""), std::string::npos)
        << e.what();
  }
  {
    GmshNodeMeshSpec s = t_junction_spec();
    s.parts[1].groups = {"stringer"};
    PointCloud c;
    const Error e = error_of([&] { add_gmsh_nodes(c, s); });
    EXPECT_NE(e.reason().find("unknown group \"stringer\" in part \"web\""), std::string::npos)
        << e.what();
    EXPECT_NE(e.reason().find("flange, web"), std::string::npos) << e.what();
  }
  {
    GmshNodeMeshSpec s = t_junction_spec();
    s.parts.pop_back();
    s.clamped_groups = {"web"};
    PointCloud c;
    const Error e = error_of([&] { add_gmsh_nodes(c, s); });
    EXPECT_NE(e.reason().find("clamped group \"web\" is in no part"), std::string::npos)
        << e.what();
  }
  {
    GmshNodeMeshSpec s = t_junction_spec();
    s.parts[1].thickness = 0.0;
    PointCloud c;
    const Error e = error_of([&] { add_gmsh_nodes(c, s); });
    EXPECT_NE(e.reason().find("thickness must be positive"), std::string::npos) << e.what();
  }
}

// A clamped web (listed in the web's groups): its nodes off the flange are fictitious.
TEST(GmshNodes, ClampedGroupInAPart) {
  GmshNodeMeshSpec s = t_junction_spec();
  s.clamped_groups = {"web"};
  PointCloud c;
  add_gmsh_nodes(c, s);
  EXPECT_EQ(c.sets.at("web.fictitious").size(), 10u);
  EXPECT_EQ(c.sets.at("web").size(), 5u);  // the joint points are real (real in the flange)
  EXPECT_EQ(c.sets.at("web").size(), c.sets.at("junction").size());
  for (Index p : c.sets.at("web.fictitious")) EXPECT_GT(c.x[p].z(), 0.0);
  EXPECT_EQ(c.sets.count("web.web_top"), 0u);  // curve sets hold real points only
}

std::string t_junction_yaml() {
  return "material: {E: 200.0e9, nu: 0.3}\n"
         "shell:\n"
         "  geometry:\n"
         "    type: mesh\n"
         "    points: nodes\n"
         "    file: " + kTJunction.string() + "\n"
         "    parts:\n"
         "      - {name: flange, groups: [flange], thickness: 0.02}\n"
         "      - {name: web, groups: [web], thickness: 0.01}\n";
}

// Rigid translation and infinitesimal rigid rotation of the per-node T-junction: no forces.
TEST(GmshNodes, TJunctionRigidMotionIsForceFree) {
  auto b = test::build(t_junction_yaml());
  const auto& m = b.model;
  ASSERT_EQ(m.n_points(), 35);
  ASSERT_EQ(b.c.cloud.parts.size(), 2u);
  std::vector<double> q(m.n_dofs()), f(m.n_dofs());
  for (Index p = 0; p < m.n_points(); ++p)
    for (int a = 0; a < 3; ++a) q[6 * p + a] = 1e-3 * m.cloud().x[p][a];
  m.internal_forces(q.data(), f.data());
  double fscale = 0.0;
  for (double v : f) fscale = std::max(fscale, std::abs(v));
  ASSERT_GT(fscale, 0.0);
  const Vec3 c(0.3, -0.2, 0.1), w(1e-3, -2e-3, 1.5e-3);
  for (Index p = 0; p < m.n_points(); ++p) {
    const Vec3 u = 1e-3 * c + w.cross(m.cloud().x[p]);
    for (int a = 0; a < 3; ++a) q[6 * p + a] = u[a], q[6 * p + 3 + a] = w[a];
  }
  m.internal_forces(q.data(), f.data());
  double fmax = 0.0;
  for (double v : f) fmax = std::max(fmax, std::abs(v));
  std::printf("[ gmsh     ] per-node T-junction rigid force / strain force = %.2e\n",
              fmax / fscale);
  EXPECT_LT(fmax / fscale, 1e-10);
}

TEST(GmshNodes, YamlForms) {
  // A single part: its own thickness and material; clamped nodes get all DOFs fixed.
  const std::string one =
      "material: {E: 200.0e9, nu: 0.3}\n"
      "shell:\n  name: cyl\n  thickness: 0.01\n"
      "  geometry: {type: mesh, points: nodes, file: " +
      (kData / "cylinder_panel_10x10.msh").string() + ", clamped_groups: [clamp]}\n"
      "loads:\n  - {type: edge_load, edge: free_edge, force_per_length: [0, 0, -1.0]}\n";
  const Case c1 = read_case_text(one, "test.yaml");
  ASSERT_EQ(c1.cloud.parts.size(), 1u);
  ASSERT_EQ(c1.cloud.sets.at("cyl.fictitious").size(), 11u);
  for (Index p : c1.cloud.sets.at("cyl.fictitious"))
    for (int a = 0; a < 6; ++a) EXPECT_EQ(c1.fixed[6 * p + a], 1);
  EXPECT_EQ(std::count(c1.fixed.begin(), c1.fixed.end(), 1), 66);
  double fz = 0.0;
  for (Index p = 0; p < c1.cloud.n_points(); ++p) fz += c1.f_ext[6 * p + 2];
  EXPECT_NEAR(fz, -0.7907, 1e-12);  // p × the edge's length

  // Several parts: the entries' thickness and material (default: the enclosing part's).
  const std::string two =
      "materials:\n  steel: {E: 200.0e9, nu: 0.3}\n  alu: {E: 70.0e9, nu: 0.33}\n"
      "shell:\n  material: steel\n  geometry:\n    type: mesh\n    points: nodes\n"
      "    file: " + kTJunction.string() + "\n    parts:\n"
      "      - {name: flange, groups: [flange], thickness: 0.02}\n"
      "      - {name: web, groups: [web], thickness: 0.01, material: alu}\n"
      "loads:\n  - {type: edge_load, edge: web.web_top, force_per_length: [0, 0, 2.0]}\n";
  const Case c2 = read_case_text(two, "test.yaml");
  ASSERT_EQ(c2.cloud.parts.size(), 2u);
  EXPECT_EQ(c2.cloud.n_points(), 35);
  for (Index o = 0; o < c2.cloud.n_owners(); ++o)
    EXPECT_EQ(c2.cloud.materials[c2.cloud.owner_material[o]].name,
              c2.cloud.owner_part[o] == 0 ? "steel" : "alu");
  double fz2 = 0.0;
  for (Index p = 0; p < c2.cloud.n_points(); ++p) fz2 += c2.f_ext[6 * p + 2];
  EXPECT_NEAR(fz2, 2.0, 1e-14);

  // An entry without thickness (and none in the enclosing part) and parts with points: elements.
  std::string bad = two;
  bad.replace(bad.find(", thickness: 0.01"), 17, "");
  const Error e = error_of([&] { read_case_text(bad, "test.yaml"); });
  EXPECT_NE(e.where().find("shell.geometry.parts.1.thickness"), std::string::npos) << e.what();
  std::string elems = two;
  elems.replace(elems.find("points: nodes"), 13, "points: elements");
  const Error e2 = error_of([&] { read_case_text(elems, "test.yaml"); });
  EXPECT_NE(e2.reason().find("points: nodes"), std::string::npos) << e2.what();
}

}  // namespace
}  // namespace pdshell

namespace pdshell {
namespace {

// Selections by the mesh file's node and element tags (rect_4x3_quads: nodes 101 + i + 10 j,
// elements 9..20 in rows).
TEST(GmshCase, SelectionsByNodeAndElementIds) {
  const std::string rect = (kData / "rect_4x3_quads.msh").string();
  auto mesh_case = [&](const std::string& points, const std::string& rest) {
    return "material: {E: 200.0e9, nu: 0.3}\nshell:\n  name: rect\n  thickness: 0.01\n"
           "  geometry: {type: mesh, points: " + points + ", file: " + rect + "}\n" + rest;
  };
  auto fixed_points = [](const Case& c) {
    std::vector<Index> pts;
    for (Index p = 0; p < c.cloud.n_points(); ++p)
      if (c.fixed[6 * p]) pts.push_back(p);
    return pts;
  };
  const Case ce = read_case_text(
      mesh_case("elements", "constraints:\n  - {elements: [20, 9, 9], dofs: [ux]}\n"
                            "loads:\n  - {type: point_force, part: rect, elements: 12, "
                            "force: [0, 0, 2.0]}\n"),
      "test.yaml");
  EXPECT_EQ(fixed_points(ce), (std::vector<Index>{0, 11}));
  EXPECT_EQ(ce.f_ext[6 * 3 + 2], 2.0);  // element 12: the 4th element

  const Case cn = read_case_text(
      mesh_case("nodes", "constraints:\n  - {nodes: [101, 135, 112], dofs: [ux]}\n"), "test.yaml");
  EXPECT_EQ(fixed_points(cn), (std::vector<Index>{0, 6, 19}));
  EXPECT_EQ(cn.cloud.x[6], Vec3(0.25, 0.25, 0.0));

  // Unknown ids and the wrong kind name the key, the id and the mesh file.
  const Error e1 = error_of([&] {
    read_case_text(mesh_case("nodes", "constraints:\n  - {nodes: [101, 999], dofs: [ux]}\n"),
                   "test.yaml");
  });
  EXPECT_NE(e1.where().find("test.yaml: constraints.0.nodes"), std::string::npos) << e1.what();
  EXPECT_NE(e1.reason().find("no node 999 in the mesh " + rect), std::string::npos) << e1.what();
  const Error e2 = error_of([&] {
    read_case_text(mesh_case("elements", "constraints:\n  - {elements: [8], dofs: [ux]}\n"),
                   "test.yaml");
  });
  EXPECT_NE(e2.reason().find("no element 8"), std::string::npos) << e2.what();  // a line element
  const Error e3 = error_of([&] {
    read_case_text(mesh_case("elements", "constraints:\n  - {nodes: [101], dofs: [ux]}\n"),
                   "test.yaml");
  });
  EXPECT_NE(e3.reason().find("select by elements"), std::string::npos) << e3.what();
  const Error e4 = error_of([&] {
    read_case_text(mesh_case("nodes", "constraints:\n  - {nodes: [101.5], dofs: [ux]}\n"),
                   "test.yaml");
  });
  EXPECT_NE(e4.reason().find("expected integer node ids, found '101.5'"), std::string::npos)
      << e4.what();
  const Error e5 = error_of([&] {
    read_case_text(mesh_case("nodes", "constraints:\n  - {nodes: [101], set: all, dofs: [ux]}\n"),
                   "test.yaml");
  });
  EXPECT_NE(e5.reason().find("give only one of"), std::string::npos) << e5.what();

  // A mesh part whose points are joined into a plate's (the same centroids) keeps its ids.
  const std::string joined =
      "material: {E: 200.0e9, nu: 0.3}\nparts:\n"
      "  - {name: a, thickness: 0.01, geometry: {type: plate, length: 1, width: 0.75, nx: 4, "
      "ny: 3}}\n"
      "  - {name: b, thickness: 0.01, geometry: {type: mesh, file: " + rect + "}}\n"
      "constraints:\n  - {part: b, elements: [20], dofs: [ux]}\n";
  const Case c2 = read_case_text(joined, "test.yaml");
  ASSERT_EQ(c2.cloud.n_points(), 12);  // b's points are joint points of a
  const std::vector<Index> f2 = fixed_points(c2);
  ASSERT_EQ(f2.size(), 1u);
  EXPECT_NEAR((c2.cloud.x[f2[0]] - Vec3(0.875, 0.625, 0.0)).norm(), 0.0, 1e-15);
  // Two meshes: `part` says which.
  const std::string two =
      "material: {E: 200.0e9, nu: 0.3}\nparts:\n"
      "  - {name: a, thickness: 0.01, geometry: {type: mesh, file: " + rect + "}}\n"
      "  - {name: b, thickness: 0.01, geometry: {type: mesh, file: " + rect + ", scale: 2}}\n";
  const Case c3 = read_case_text(two + "constraints:\n  - {part: b, elements: [9], dofs: [ux]}\n",
                                 "test.yaml");
  EXPECT_EQ(fixed_points(c3), (std::vector<Index>{12}));
  const Error e6 = error_of([&] {
    read_case_text(two + "constraints:\n  - {elements: [9], dofs: [ux]}\n", "test.yaml");
  });
  EXPECT_NE(e6.reason().find("several meshes"), std::string::npos) << e6.what();
}

}  // namespace
}  // namespace pdshell

namespace pdshell {
namespace {

// A clamped group narrower than δ gives a warning naming it, its width and δ; 4 element columns
// of the 20 x 20 panel (4 h > 3.015 h) give none.
TEST(GmshCase, NarrowClampedGroupWarns) {
  const std::string narrow =
      "material: {E: 200.0e9, nu: 0.3}\nshell:\n  name: cyl\n  thickness: 0.01\n"
      "  geometry: {type: mesh, points: nodes, file: " +
      (kData / "cylinder_panel_10x10.msh").string() + ", clamped_groups: [clamp]}\n";
  const Case c = read_case_text(narrow, "test.yaml");
  ASSERT_EQ(c.warnings.size(), 1u);
  const std::string& w = c.warnings[0];
  EXPECT_NE(w.find("test.yaml: shell.geometry.clamped_groups: the clamped group \"clamp\" of part "
                   "\"cyl\" is 0.07"), std::string::npos) << w;  // one row of 10 over 0.7907 m
  EXPECT_NE(w.find("narrower than the horizon delta = 0.23"), std::string::npos) << w;
  // With a horizon below one row's width: no warning.
  const Case c1 =
      read_case_text(narrow, "test.yaml", {"model.horizon_factor=1", "shell.horizon_spacing=0.07"});
  EXPECT_TRUE(c1.warnings.empty()) << c1.warnings[0];
  for (const char* points : {"elements", "nodes"}) {
    const std::string wide =
        "material: {E: 200.0e9, nu: 0.3}\nshell:\n  thickness: 0.1\n  geometry: {type: mesh, "
        "points: " + std::string(points) + ", file: " +
        (kData / "cylinder_panel_20x20_clamp4.msh").string() + ", clamped_groups: [clamp]}\n";
    const Case c2 = read_case_text(wide, "test.yaml");
    EXPECT_TRUE(c2.warnings.empty()) << points << ": " << c2.warnings[0];
    const Case c3 = read_case_text(wide, "test.yaml", {"model.horizon_factor=4.5"});
    ASSERT_EQ(c3.warnings.size(), 1u) << points;
    EXPECT_NE(c3.warnings[0].find("\"clamp\""), std::string::npos) << c3.warnings[0];
  }
}

}  // namespace
}  // namespace pdshell
