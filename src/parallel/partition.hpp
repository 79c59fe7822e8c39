// Domain decomposition of a point cloud over the processes of a distributed run.
//
// Point data (positions, owners, loads) is replicated: every process reads the whole case. Bonds
// and the kernel work are split: process r owns a set of points (recursive coordinate bisection,
// weighted by owners; a mirrored layer point stays with its partner, a joint point's owners stay
// together) and builds a ShellModel on its *local cloud* = its owned points (first, in global
// order) followed by its halo (every point within the largest horizon of an owned point, in
// global order). Only owned owners keep families; each is the global family in the global order
// (build_bonds sorts families by neighbour index), so a bond's global id is
// global_bond_offset[global owner] + its position in the family, and the kernel's sums for an
// owned point are the serial ones, term for term.
//
// Per force evaluation: halo DOFs come from their owners (exchange_points), the model computes
// dilatations, and the halo owners' θ, θb (wrong locally: partial families) come from their
// owners too (ShellModel::set_dilatation_exchange). A bond across processes is stored on both
// sides (k→j with k owned here, j→k on j's process) and is decided from the same DOFs and θ of
// both ends by the same symmetric formula, so both sides break it alike.
#pragma once
#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "parallel/comm.hpp"
#include "points/point_cloud.hpp"

namespace pdshell {

class ShellModel;

class Partition {
 public:
  Comm comm;
  Index n_owned = 0;                          // local points [0, n_owned) are owned, the rest halo
  Index n_owned_owners = 0;                   // local owners [0, n_owned_owners) are owned
  std::vector<Index> global_point;            // local point -> global point
  std::vector<Index> global_owner;            // local owner -> global owner
  std::vector<int> rank_of;                   // global point -> owning process (every process)
  std::vector<Index> global_owner_offset;     // global point -> its first global owner
  std::vector<BondIndex> global_bond_offset;  // global owner -> its first global bond (size +1)

  Index n_global_points() const { return static_cast<Index>(rank_of.size()); }
  std::int64_t n_global_bonds() const { return global_bond_offset.back(); }

  // data[stride·P + c] of every halo point P := its owner's value (owned → halo copies).
  void exchange_points(double* data, int stride) const;
  // Per-owner arrays (θ, θb): the halo owners' values from their owners; a and b together.
  void exchange_owners(double* a, double* b) const;
  // data of every owned point += the halo copies' values on the other processes (then the halo
  // entries are left as they were): sums that scatter to neighbours (Gershgorin rows).
  void fold_points(double* data, int stride) const;

  // Owned points' values (stride per point) of every process on rank 0, in global order
  // (size n_global_points·stride there; empty elsewhere).
  std::vector<double> gather_points(const double* local, int stride) const;
  // Owned owners' bond states on rank 0 in the global bond numbering (empty elsewhere).
  std::vector<std::uint8_t> gather_bonds(const std::vector<std::uint8_t>& local) const;
  // Local copies of global per-point (stride) and per-bond arrays (a restart read everywhere).
  template <class T>
  std::vector<T> local_points(const std::vector<T>& global, int stride) const {
    std::vector<T> out(global_point.size() * stride);
    for (std::size_t P = 0; P < global_point.size(); ++P)
      for (int c = 0; c < stride; ++c)
        out[stride * P + c] = global[std::size_t(stride) * global_point[P] + c];
    return out;
  }
  std::vector<std::uint8_t> local_bonds(const std::vector<std::uint8_t>& global,
                                        const std::vector<BondIndex>& local_offset) const;
  // Σ of per-DOF terms (6 DOFs per owned point) in the global DOF order, the serial sum's order:
  // gathered on rank 0, summed, broadcast. For sums that steer the run (the stable step), so a
  // distributed run takes the serial run's step bit for bit.
  // k sums at once: terms[k·i + s] is owned DOF i's term of sum s.
  void ordered_sums(const std::vector<double>& terms, int k, double* out) const;

  struct Peer {
    int rank = -1;
    std::vector<Index> send_points, recv_points;  // local points, in global order
    std::vector<Index> send_owners, recv_owners;  // their owners
  };
  std::vector<Peer> peers;
};

// Splits `global` among comm's processes; returns the partition and fills `local` (this process's
// owned points and halo, with their owners and the mirrored points whose point is owned).
// Throws pdshell::Error for options that are not distributed (lattice correction).
Partition partition_cloud(const PointCloud& global, const Comm& comm, PointCloud& local);
// The share of process `rank` of `size` without communicating (the partition itself needs none;
// unit tests look at every process's share from one process). The result's comm is serial.
Partition partition_cloud(const PointCloud& global, int rank, int size, PointCloud& local);

// Makes `model` (built on the local cloud) this process's share: drops the halo owners'
// families, orders the owned ones as in the global model, numbers bonds globally and installs the
// dilatation exchange. `part` must outlive the model's use.
void distribute_model(ShellModel& model, Partition& part);

}  // namespace pdshell
