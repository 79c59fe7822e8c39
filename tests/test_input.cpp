// (h) Bad input gets a clear error naming the file, the key and the reason.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "test_util.hpp"

namespace pdshell {
namespace {

const std::string kGood = R"(material: {E: 200.0e9, nu: 0.3}
shell:
  geometry: {type: plate, length: 1.0, width: 1.0, nx: 10, ny: 10}
  thickness: 0.1
  clamped: [left]
loads:
  - {type: edge_load, edge: right, force_per_length: [0, 0, -1.0e3]}
)";

// Expects read_case_text to throw an Error whose message contains every fragment.
void expect_error(const std::string& yaml, const std::vector<std::string>& fragments,
                  const std::vector<std::string>& overrides = {}) {
  try {
    read_case_text(yaml, "bad.yaml", overrides);
    ADD_FAILURE() << "no error for:\n" << yaml;
  } catch (const Error& e) {
    const std::string msg = e.what();
    for (const auto& f : fragments)
      EXPECT_NE(msg.find(f), std::string::npos) << "message '" << msg << "' lacks '" << f << "'";
  }
}

TEST(Input, GoodCaseReads) {
  Case c = read_case_text(kGood, "good.yaml");
  EXPECT_EQ(c.cloud.n_points(), 100 + 4 * 10);  // 4 fictitious layers on the left
}

TEST(Input, MalformedYaml) { expect_error("shell: [1, 2\nmaterial: {", {"bad.yaml", "malformed YAML"}); }

TEST(Input, MissingRequiredKey) {
  std::string y = kGood;
  y.replace(y.find("  thickness: 0.1\n"), 16, "");
  expect_error(y, {"bad.yaml", "shell.thickness", "missing"});
}

TEST(Input, UnknownKeyListsKnownOnes) {
  std::string y = kGood;
  y.replace(y.find("nx: 10"), 6, "nxx: 10");
  expect_error(y, {"bad.yaml", "shell.geometry.nx", "missing", "unknown key(s) here: nxx"});
  std::string z = kGood;
  z.replace(z.find("nx: 10"), 6, "nx: 10, colour: red");
  expect_error(z, {"bad.yaml", "shell.geometry.colour", "unknown key", "nx", "spacing"});
}

TEST(Input, PoissonRatioAtLeastHalf) {
  expect_error(kGood, {"bad.yaml", "material.nu", "Poisson"}, {"material.nu=0.5"});
}

TEST(Input, NonPositiveThickness) {
  expect_error(kGood, {"bad.yaml", "shell.thickness", "positive"}, {"shell.thickness=0"});
  expect_error(kGood, {"shell.thickness", "positive"}, {"shell.thickness=-0.1"});
}

TEST(Input, HorizonFactorBelowOne) {
  expect_error(kGood, {"bad.yaml", "model.horizon_factor", ">= 1"}, {"model.horizon_factor=0.9"});
}

TEST(Input, LoadOnMissingEdge) {
  std::string y = kGood;
  y.replace(y.find("edge: right"), 11, "edge: rigth");
  expect_error(y, {"bad.yaml", "loads.0.edge", "rigth", "shell.right"});
}

TEST(Input, ClampOnMissingEdge) {
  expect_error(kGood, {"bad.yaml", "shell.clamped", "middle"}, {"shell.clamped=[middle]"});
}

TEST(Input, NotANumber) {
  expect_error(kGood, {"bad.yaml", "shell.geometry.length", "expected a number"},
               {"shell.geometry.length=abc"});
}

TEST(Input, UnknownLoadTypeListsKnown) {
  std::string y = kGood;
  y.replace(y.find("type: edge_load"), 15, "type: edgeload");
  expect_error(y, {"loads.0.type", "edgeload", "edge_load", "pressure"});
}

TEST(Input, OverridesUseDottedKeys) {
  Case c = read_case_text(kGood, "good.yaml", {"shell.geometry.nx=20", "shell.geometry.ny=20"});
  EXPECT_EQ(c.cloud.n_points(), 400 + 4 * 20);
  expect_error(kGood, {"--set", "key=value"}, {"shell.thickness"});
}


// regions: a groove by expression, a no-fail zone; bad regions name their key.
TEST(Input, RegionsSetThicknessAndNoFailZones) {
  Case c = read_case_text(std::string(kGood) +
                              "regions:\n  - {where: \"abs(x - 0.5) < 0.05\", thickness: 0.002}\n"
                              "  - {box: [[0, 0, -1], [0.2, 1, 1]], breakable: false}\n",
                          "good.yaml");
  int thin = 0, no_fail = 0;
  for (Index o = 0; o < c.cloud.n_owners(); ++o) {
    const double x = c.cloud.x[c.cloud.owner_point[o]][0];
    const bool in_groove = std::abs(x - 0.5) < 0.05;
    EXPECT_EQ(c.cloud.owner_thickness[o] == 0.002, in_groove) << "x = " << x;
    thin += in_groove;
    const auto& m = c.cloud.materials[c.cloud.owner_material[o]];
    if (x >= 0 && x <= 0.2) {
      EXPECT_EQ(m.Gc, 0.0);
      EXPECT_NE(m.name.find("no fail"), std::string::npos);
      ++no_fail;
    }
  }
  EXPECT_GT(thin, 0);
  EXPECT_GT(no_fail, 0);
  const std::string g = kGood;
  expect_error(g + "regions:\n  - {where: \"x <\", thickness: 0.002}\n",
               {"bad.yaml", "regions.0.where", "cannot evaluate"});
  expect_error(g + "regions:\n  - {where: \"x > 5\", thickness: 0.002}\n",
               {"regions.0.where", "selects no points"});
  expect_error(g + "regions:\n  - {set: all, thickness: -1}\n",
               {"regions.0.thickness", "positive"});
  expect_error(g + "regions:\n  - {set: all}\n", {"regions.0", "thickness"});
  expect_error(g + "output: {snapshots: [2, 1]}\n", {"output.snapshots", "increase"});
}

}  // namespace
}  // namespace pdshell
