// Loads and conditions of explicit dynamics (seed §7.6–7.7): prescribed temperature histories,
// random thickness, penalty contact with a rigid plane, the fluid-inertia pressure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>

#include "core/error.hpp"
#include "solver/explicit.hpp"
#include "test_util.hpp"

namespace pdshell {
namespace {

const double kPi = 3.14159265358979323846;

// Expects reading `yaml` to fail with an error whose text contains every fragment.
void expect_error(const std::string& yaml, const std::vector<std::string>& fragments) {
  try {
    read_case_text(yaml, "test.yaml");
    ADD_FAILURE() << "accepted: " << yaml;
  } catch (const Error& e) {
    for (const auto& f : fragments)
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what() << " lacks " << f;
  }
}

// Temperature entries: selections, values and expressions add up; histories scale them
// (linear or step); a history needs the explicit solver.
TEST(Dynamics, TemperatureEntriesAndHistories) {
  const std::string y = test::plate_yaml(
      10, 1.0, 0.01, 0.3,
      "temperature:\n"
      "  - {value: 10.0}\n"
      "  - {value: 80.0, where: \"x < 0.5\", history: [[0, 0], [1.0e-3, 1.0]]}\n"
      "  - {expression: \"100*y\", box: [[0.5, 0, -1], [1, 1, 1]],\n"
      "     history: [[0, 0], [2.0e-3, 1.0], [3.0e-3, 0.5]], interpolation: step}\n"
      "solver: {type: explicit, end_time: 1.0e-3}\n");
  const Case c = read_case_text(y, "test.yaml");
  const auto& loads = c.explicit_dynamics.temperature;
  ASSERT_EQ(loads.size(), 3u);
  // At t = 0 the case holds the t = 0 field: only the constant entry.
  for (Index p = 0; p < c.cloud.n_points(); ++p) EXPECT_DOUBLE_EQ(c.cloud.temperature[p], 10.0);
  EXPECT_DOUBLE_EQ(temperature_factor(loads[1], 0.5e-3), 0.5);
  EXPECT_DOUBLE_EQ(temperature_factor(loads[1], 5e-3), 1.0);
  EXPECT_DOUBLE_EQ(temperature_factor(loads[2], 1.9e-3), 0.0);
  EXPECT_DOUBLE_EQ(temperature_factor(loads[2], 2.5e-3), 1.0);
  EXPECT_DOUBLE_EQ(temperature_factor(loads[2], 3.0e-3), 0.5);
  std::vector<double> T;
  apply_temperatures(loads, 2.5e-3, T);
  for (Index p = 0; p < c.cloud.n_points(); ++p) {
    const Vec3& x = c.cloud.x[p];
    const double expect = 10.0 + (x[0] < 0.5 ? 80.0 : 0.0) + (x[0] >= 0.5 ? 100.0 * x[1] : 0.0);
    EXPECT_NEAR(T[p], expect, 1e-12) << "point " << p;
  }
  expect_error(test::plate_yaml(10, 1.0, 0.01, 0.3,
                                "temperature: {value: 5, history: [[0, 0], [1, 1]]}\n"),
               {"temperature", "explicit"});
  expect_error(test::plate_yaml(10, 1.0, 0.01, 0.3,
                                "temperature: {value: 5, interpolation: step}\n"
                                "solver: {type: explicit, end_time: 1}\n"),
               {"temperature.interpolation", "needs a history"});
  expect_error(test::plate_yaml(10, 1.0, 0.01, 0.3, "temperature: [{value: 5, where: \"x > 2\"}]\n"),
               {"temperature.0.where", "selects no points"});
}

// A free plate heated slowly (ramp over many membrane periods, with damping) expands freely:
// u = α ΔT (x − x_c) at every point, within 1% of the corner value.
TEST(Dynamics, RampedTemperatureGivesFreeThermalExpansion) {
  const std::string y = test::plate_yaml(
      12, 0.12, 0.01, 0.3,
      "temperature: {value: 100.0, history: [[0, 0], [2.0e-4, 1.0]]}\n"
      "solver: {type: explicit, end_time: 8.0e-4, damping: 2.0e4}\n",
      "[]", 1.0e-5);
  auto b = test::build(y, {"material.rho=7850"});
  auto pb = b.problem();
  ExplicitSettings s = b.c.explicit_dynamics;
  s.progress_interval_s = 0;
  ExplicitState st = initial_explicit_state(pb);
  solve_explicit(pb, b.model, s, st);
  double worst = 0.0, corner = 0.0;
  for (Index p = 0; p < b.model.n_points(); ++p) {
    const Vec3& x = b.model.cloud().x[p];
    for (int a = 0; a < 2; ++a) {
      const double expect = 1.0e-5 * 100.0 * (x[a] - 0.06);
      corner = std::max(corner, std::abs(expect));
      worst = std::max(worst, std::abs(st.q[6 * p + a] - expect));
    }
    EXPECT_DOUBLE_EQ(b.model.cloud().temperature[p], 100.0);
  }
  std::printf("[ dynamics ] ramped ΔT = 100 K: max |u − α ΔT (x − xc)| = %.3e m (corner %.3e m)\n",
              worst, corner);
  EXPECT_LT(worst, 0.01 * corner);
}

// Random thickness: reproducible with its seed, inside its range, with the stated moments.
TEST(Dynamics, RandomThickness) {
  auto thick = [](const std::string& spec) {
    const Case c = read_case_text(
        "material: {E: 1.0e9, nu: 0.3}\nshell:\n  geometry: {type: plate, length: 1, width: 1, "
        "nx: 100, ny: 100}\n  thickness: " + spec + "\n", "test.yaml");
    return c.cloud.owner_thickness;
  };
  const auto a = thick("{mean: 1.0e-3, distribution: uniform, spread: 1.0e-4, seed: 7}");
  const auto b = thick("{mean: 1.0e-3, distribution: uniform, spread: 1.0e-4, seed: 7}");
  const auto c = thick("{mean: 1.0e-3, distribution: uniform, spread: 1.0e-4, seed: 8}");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  auto moments = [](const std::vector<double>& v) {
    const double m = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
    double s2 = 0.0;
    for (double x : v) s2 += (x - m) * (x - m);
    return std::pair{m, std::sqrt(s2 / (v.size() - 1))};
  };
  const auto [mu, sd] = moments(a);
  EXPECT_NEAR(mu, 1.0e-3, 3.0 * 1.0e-4 / std::sqrt(3.0 * a.size()));
  EXPECT_NEAR(sd / (1.0e-4 / std::sqrt(3.0)), 1.0, 0.03);
  EXPECT_GE(*std::min_element(a.begin(), a.end()), 0.9e-3);
  EXPECT_LE(*std::max_element(a.begin(), a.end()), 1.1e-3);
  const auto n = thick("{mean: 1.0e-3, distribution: normal, std: 1.0e-4, seed: 3}");
  const auto [mn, sn] = moments(n);
  EXPECT_NEAR(mn, 1.0e-3, 3.0 * 1.0e-4 / std::sqrt(double(n.size())));
  EXPECT_NEAR(sn / 0.9866e-4, 1.0, 0.03);  // std of N(0, 1) truncated at ±3: 0.9866
  EXPECT_GE(*std::min_element(n.begin(), n.end()), 0.7e-3);
  EXPECT_LE(*std::max_element(n.begin(), n.end()), 1.3e-3);
  // The uniform transform is fixed (core/random.hpp): the first draw of seed 7 is stable.
  std::mt19937_64 g(7);
  EXPECT_DOUBLE_EQ(a[0], 1.0e-3 + 1.0e-4 * (2.0 * (double(g() >> 11) * 0x1.0p-53) - 1.0));
  const std::string plate = "material: {E: 1.0e9, nu: 0.3}\nshell:\n  geometry: {type: plate, "
                            "length: 1, width: 1, nx: 10, ny: 10}\n  thickness: ";
  expect_error(plate + "{mean: 1.0e-3, spread: 1.0e-3}\n", {"shell.thickness.spread", "positive"});
  expect_error(plate + "{mean: 1.0e-3, distribution: beta, spread: 1.0e-4}\n",
               {"shell.thickness.distribution", "uniform, normal"});
  expect_error(plate + "{mean: 1.0e-3, distribution: normal, spread: 1.0e-4}\n",
               {"shell.thickness.spread", "std"});
  // A region draws its own thickness per selected point.
  const Case r = read_case_text(plate + "1.0e-3\nregions:\n  - {where: \"x < 0.5\", thickness: "
                                        "{mean: 2.0e-3, spread: 1.0e-4, seed: 2}}\n",
                                "test.yaml");
  for (Index p = 0; p < r.cloud.n_points(); ++p) {
    const double h = r.cloud.owner_thickness[p];
    if (r.cloud.x[p][0] < 0.5)
      EXPECT_TRUE(h >= 1.9e-3 && h <= 2.1e-3) << h;
    else
      EXPECT_DOUBLE_EQ(h, 1.0e-3);
  }
}

// A free flat plate falling onto the ground plane bounces back: penalty contact is elastic, so
// the rebound velocity equals the impact velocity and the total energy is conserved.
TEST(Dynamics, ContactPlaneBounce) {
  const std::string y = test::plate_yaml(
      8, 0.08, 0.01, 0.3,
      "initial_velocity:\n  - {velocity: [0, 0, -1.0]}\n"
      "contact:\n  - {type: plane, point: [0, 0, -1.0e-6], normal: [0, 0, 2]}\n"
      "solver: {type: explicit, end_time: 1.0e-4}\n");
  auto b = test::build(y, {"material.rho=7850"});
  auto pb = b.problem();
  ExplicitSettings s = b.c.explicit_dynamics;
  ASSERT_EQ(s.contact.size(), 1u);
  EXPECT_DOUBLE_EQ(s.contact[0].normal[2], 1.0);
  s.progress_interval_s = 0;
  s.energy_every = 1;
  ExplicitState st = initial_explicit_state(pb, {}, b.c.initial_velocity);
  solve_explicit(pb, b.model, s, st);
  double vz = 0.0, m = 0.0, contact_max = 0.0, worst = 0.0, zmin = 1.0;
  const ExplicitMasses M = explicit_masses(pb);
  for (Index p = 0; p < b.model.n_points(); ++p) vz += M.mass[p] * st.v[6 * p + 2], m += M.mass[p];
  vz /= m;
  const double E0 = st.energy.front().total();
  for (const auto& e : st.energy) {
    contact_max = std::max(contact_max, e.contact);
    worst = std::max(worst, std::abs(e.total() - E0) / E0);
  }
  for (Index p = 0; p < b.model.n_points(); ++p) zmin = std::min(zmin, st.q[6 * p + 2]);
  std::printf("[ dynamics ] bounce: rebound vz = %.5f m/s (impact -1), max contact energy %.3f "
              "E0, max |E - E0|/E0 = %.2e, %ld steps (dt %.3e s)\n",
              vz, contact_max / E0, worst, st.step, st.dt);
  EXPECT_GT(contact_max, 0.5 * E0);  // the plate really was in contact
  EXPECT_NEAR(vz, 1.0, 0.02);
  EXPECT_LT(worst, 0.02);
  EXPECT_GT(zmin, -1.0e-6);  // it left the plane
  // The automatic contact springs (κ = 0.01) enter the stable step: ω² grows by 1%.
  const double dt_free = stable_time_step(pb, M);
  EXPECT_NEAR(st.dt, s.safety * dt_free / std::sqrt(1.01), 1e-12 * dt_free);
  expect_error(y + "loads: []\n" + "x: 1\n", {"x"});
  expect_error(test::plate_yaml(8, 0.08, 0.01, 0.3,
                                "contact:\n  - {type: plane, point: [0, 0, 0], normal: [0, 0, 1]}\n"),
               {"contact", "explicit"});
  expect_error(test::plate_yaml(8, 0.08, 0.01, 0.3,
                                "contact:\n  - {type: sphere, point: [0, 0, 0], normal: [0, 0, 1]}\n"
                                "solver: {type: explicit, end_time: 1}\n"),
               {"contact.0.type", "plane"});
}

// Fluid inertia (seed Eq. 63–67) in a closed sphere of radius R: p = ρ |a| H on the lower half,
// so the total force is ρ |a| V (the contents' inertia) against a, the bottom pressure ρ |a| 2R,
// and the upper half carries nothing.
TEST(Dynamics, FluidInertiaInSphere) {
  const double R = 0.05, rho = 1000.0, acc = 2.0e4;
  const std::string sphere =
      "material: {E: 1.0e9, nu: 0.3, rho: 1000}\nshell:\n  geometry: {type: revolution, r: "
      "\"0.05*cos(t)\", z: \"0.05*sin(t)\", t: [-1.5707963267948966, 1.5707963267948966], "
      "n_phi: 96, n_t: 48}\n  thickness: 0.001\n";
  const Case c = read_case_text(
      sphere + "loads:\n  - {type: fluid_inertia, density: 1000, acceleration: [0, 0, 2.0e4]}\n",
      "test.yaml");
  Vec3 F = Vec3::Zero();
  double p_bottom = 0.0, upper = 0.0;
  Index bottom = 0;
  for (Index p = 0; p < c.cloud.n_points(); ++p) {
    const Vec3 f(&c.f_ext[6 * p]);
    F += f;
    if (c.cloud.x[p][2] > 0.0) upper += f.norm();
    if (c.cloud.x[p][2] < c.cloud.x[bottom][2]) bottom = p;
  }
  p_bottom = Vec3(&c.f_ext[6 * bottom]).norm() / c.cloud.owner_area[bottom];
  const double V = 4.0 / 3.0 * kPi * R * R * R;
  std::printf("[ dynamics ] fluid inertia in a sphere: F = [%.3e, %.3e, %.4f] N (ρ|a|V = %.4f), "
              "bottom pressure %.1f Pa (ρ|a|2R = %.1f)\n",
              F[0], F[1], F[2], rho * acc * V, p_bottom, rho * acc * 2 * R);
  EXPECT_NEAR(F[2] / (-rho * acc * V), 1.0, 0.01);
  EXPECT_LT(std::hypot(F[0], F[1]), 1e-9 * rho * acc * V);
  EXPECT_NEAR(p_bottom / (rho * acc * 2 * R), 1.0, 0.01);
  EXPECT_EQ(upper, 0.0);
  // An open bowl (lower hemisphere) has nothing above its points: refused.
  expect_error("material: {E: 1.0e9, nu: 0.3}\nshell:\n  geometry: {type: revolution, r: "
               "\"0.05*cos(t)\", z: \"0.05*sin(t)\", t: [-1.5707963267948966, -0.2], n_phi: 48, "
               "n_t: 12}\n  thickness: 0.001\nloads:\n  - {type: fluid_inertia, density: 1000, "
               "acceleration: [0, 0, 1]}\n",
               {"loads.0.acceleration", "closed surface"});
}

}  // namespace
}  // namespace pdshell
