// Domain decomposition (parallel/partition.hpp), every process's share computed in one process:
// the shares cover the points once, mirrored points stay with their partners, each halo holds
// every bonded neighbour, the halo plans of two processes match, and an owned owner's family on
// its process is the global family, bond for bond, in the global order.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "io/case.hpp"
#include "run/case_build.hpp"
#include "model/shell_model.hpp"
#include "parallel/partition.hpp"
#include "test_util.hpp"

using namespace pdshell;

namespace {

void check_partition(const Case& c, int np) {
  SCOPED_TRACE("processes " + std::to_string(np));
  PointCloud global = c.cloud;
  if (global.owner_offset.size() != std::size_t(global.n_points()) + 1) global.finalize();
  const ShellModel whole(global, c.model);
  const Bonds& gb = whole.bonds();
  const Index n = global.n_points();
  std::int64_t n_broken = 0, n_joint = 0;
  for (auto m : gb.intact) n_broken += m == 0;
  for (Index p = 0; p < n; ++p) n_joint += global.owner_offset[p + 1] - global.owner_offset[p] > 1;
  if (c.cloud.parts.size() > 1) EXPECT_GT(n_joint, 0);
  if (!c.model.cracks.empty()) EXPECT_GT(n_broken, 0);

  std::vector<Partition> parts;
  std::vector<PointCloud> locals(np);
  for (int r = 0; r < np; ++r) parts.push_back(partition_cloud(global, r, np, locals[r]));

  std::vector<int> owned_by(n, -1);
  for (int r = 0; r < np; ++r) {
    const Partition& p = parts[r];
    EXPECT_EQ(p.rank_of, parts[0].rank_of);  // every process computes the same ownership
    EXPECT_GT(p.n_owned, 0);
    for (Index P = 0; P < p.n_owned; ++P) {
      const Index g = p.global_point[P];
      EXPECT_EQ(owned_by[g], -1) << "point " << g << " owned twice";
      owned_by[g] = r;
      EXPECT_EQ(p.rank_of[g], r);
    }
    // Balanced to within a few percent (one part: owners ~ points).
    EXPECT_NEAR(double(p.n_owned), double(n) / np, 0.05 * n / np + 2);
  }
  for (Index g = 0; g < n; ++g) EXPECT_GE(owned_by[g], 0) << "point " << g << " not owned";
  for (const auto& gh : global.ghosts) EXPECT_EQ(owned_by[gh.point], owned_by[gh.partner]);

  for (int r = 0; r < np; ++r) {
    const Partition& p = parts[r];
    std::vector<Index> local_of(n, -1);
    for (std::size_t P = 0; P < p.global_point.size(); ++P) local_of[p.global_point[P]] = Index(P);
    // Each owned owner's neighbours are local: the halo holds every bonded point.
    for (Index P = 0; P < p.n_owned; ++P) {
      const Index g = p.global_point[P];
      for (Index k = global.owner_offset[g]; k < global.owner_offset[g + 1]; ++k)
        for (BondIndex i = gb.offset[k]; i < gb.offset[k + 1]; ++i)
          EXPECT_GE(local_of[global.owner_point[gb.nbr[i]]], 0);
    }
    // What r sends to s is what s receives from r, point for point.
    for (const auto& peer : p.peers) {
      const auto& other = parts[peer.rank];
      auto it = std::find_if(other.peers.begin(), other.peers.end(),
                             [&](const Partition::Peer& q) { return q.rank == r; });
      ASSERT_NE(it, other.peers.end());
      std::vector<Index> sent, received;
      for (Index P : peer.send_points) sent.push_back(p.global_point[P]);
      for (Index P : it->recv_points) received.push_back(other.global_point[P]);
      EXPECT_EQ(sent, received);
      EXPECT_EQ(peer.send_owners.size(), it->recv_owners.size());
    }
    // The local model's owned families are the global ones, in the global order.
    ShellModel local(locals[r], c.model);
    Partition pr = p;
    distribute_model(local, pr);
    const Bonds& lb = local.bonds();
    EXPECT_EQ(lb.offset.back(), lb.offset[pr.n_owned_owners]);  // halo families dropped
    EXPECT_TRUE(std::all_of(local.cloud().ghosts.begin(), local.cloud().ghosts.end(),
                            [&](const Ghost& g) { return g.point < pr.n_owned; }));
    for (Index k = 0; k < pr.n_owned_owners; ++k) {
      const Index gk = pr.global_owner[k];
      ASSERT_EQ(lb.offset[k + 1] - lb.offset[k], gb.offset[gk + 1] - gb.offset[gk]);
      for (BondIndex a = 0; a < lb.offset[k + 1] - lb.offset[k]; ++a) {
        const BondIndex i = lb.offset[k] + a, j = gb.offset[gk] + a;
        ASSERT_EQ(pr.global_owner[lb.nbr[i]], gb.nbr[j]);
        EXPECT_EQ(lb.xi[i], gb.xi[j]);
        EXPECT_EQ(lb.inv_xi[i], gb.inv_xi[j]);
        EXPECT_EQ(lb.intact[i], gb.intact[j]);
        for (int d = 0; d < 3; ++d) EXPECT_EQ(lb.t[3 * i + d], gb.t[3 * j + d]);
        for (int d = 0; d < 3; ++d) EXPECT_EQ(lb.n[3 * i + d], gb.n[3 * j + d]);
      }
    }
  }
}

}  // namespace

TEST(Partition, PlateWithMirroredEdgeAndCrack) {
  const Case c =
      read_case_text(test::plate_yaml(20, 0.2, 0.01, 0.3,
                                      "  supports:\n    - {edge: bottom, mirror: [uy, rx, rz]}\n"
                                      "cracks:\n  - {from: [0.05, 0.1, 0], to: [0.15, 0.1, 0]}\n",
                                      "[left]"),
                     "partition.yaml");
  ASSERT_FALSE(c.cloud.ghosts.empty());
  for (int np : {2, 3, 4}) check_partition(c, np);
}

TEST(Partition, JointsKeepTheirOwners) {
  const Case c = read_case(std::string(PDSHELL_SOURCE_DIR) + "/examples/03b_t_joint/case.yaml",
                           {"parts.0.geometry.nx=25", "parts.0.geometry.ny=11",
                            "parts.1.geometry.nx=25", "parts.1.geometry.ny=5"});
  for (int np : {2, 3}) check_partition(c, np);
}
