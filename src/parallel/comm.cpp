#include "parallel/comm.hpp"

#include <algorithm>

#ifdef PDSHELL_HAVE_MPI
#include <mpi.h>
#endif

namespace pdshell {

namespace {
Comm::Traffic g_traffic;  // this process's (MPI calls are made outside parallel regions)
}  // namespace
Comm::Traffic Comm::traffic() { return g_traffic; }

#ifdef PDSHELL_HAVE_MPI

namespace {
bool mpi_running() {
  int init = 0, fin = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&fin);
  return init && !fin;
}
}  // namespace

Comm Comm::world() {
  Comm c;
  if (mpi_running()) {
    MPI_Comm_rank(MPI_COMM_WORLD, &c.rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &c.size_);
  }
  return c;
}

void Comm::sum(double* v, int n) const {
  if (size_ == 1) return;
  MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  ++g_traffic.reductions;
}
double Comm::sum(double v) const {
  sum(&v, 1);
  return v;
}
std::int64_t Comm::sum(std::int64_t v) const {
  if (size_ == 1) return v;
  MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  ++g_traffic.reductions;
  return v;
}
double Comm::max(double v) const {
  if (size_ == 1) return v;
  MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  ++g_traffic.reductions;
  return v;
}
void Comm::broadcast(double* v, int n, int root) const {
  if (size_ > 1) MPI_Bcast(v, n, MPI_DOUBLE, root, MPI_COMM_WORLD);
}
void Comm::barrier() const {
  if (size_ > 1) MPI_Barrier(MPI_COMM_WORLD);
}

void Comm::exchange(const std::vector<int>& peers, const std::vector<std::vector<double>>& send,
                    std::vector<std::vector<double>>& recv) const {
  if (peers.empty()) return;
  ++g_traffic.exchanges;
  g_traffic.messages += std::int64_t(peers.size());
  for (const auto& m : send) g_traffic.bytes += std::int64_t(sizeof(double) * m.size());
  std::vector<MPI_Request> req(2 * peers.size());
  for (std::size_t i = 0; i < peers.size(); ++i)
    MPI_Irecv(recv[i].data(), static_cast<int>(recv[i].size()), MPI_DOUBLE, peers[i], 7,
              MPI_COMM_WORLD, &req[i]);
  for (std::size_t i = 0; i < peers.size(); ++i)
    MPI_Isend(send[i].data(), static_cast<int>(send[i].size()), MPI_DOUBLE, peers[i], 7,
              MPI_COMM_WORLD, &req[peers.size() + i]);
  MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
}

namespace {
template <class T>
void gather_impl(const std::vector<T>& local, std::vector<std::vector<T>>& all, int rank, int size,
                 MPI_Datatype type) {
  int n = static_cast<int>(local.size());
  std::vector<int> counts(size, 0), displ(size, 0);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<T> flat;
  if (rank == 0) {
    for (int r = 1; r < size; ++r) displ[r] = displ[r - 1] + counts[r - 1];
    flat.resize(std::size_t(displ[size - 1]) + counts[size - 1]);
  }
  MPI_Gatherv(local.data(), n, type, flat.data(), counts.data(), displ.data(), type, 0,
              MPI_COMM_WORLD);
  all.clear();
  if (rank != 0) return;
  all.resize(size);
  for (int r = 0; r < size; ++r)
    all[r].assign(flat.begin() + displ[r], flat.begin() + displ[r] + counts[r]);
}
}  // namespace

void Comm::gather(const std::vector<double>& local, std::vector<std::vector<double>>& all) const {
  if (size_ == 1) {
    all.assign(1, local);
    return;
  }
  gather_impl(local, all, rank_, size_, MPI_DOUBLE);
}
void Comm::gather(const std::vector<std::uint8_t>& local,
                  std::vector<std::vector<std::uint8_t>>& all) const {
  if (size_ == 1) {
    all.assign(1, local);
    return;
  }
  gather_impl(local, all, rank_, size_, MPI_UINT8_T);
}

std::vector<std::int64_t> Comm::all_gather(const std::vector<std::int64_t>& local) const {
  if (size_ == 1) return local;
  int n = static_cast<int>(local.size());
  std::vector<int> counts(size_), displ(size_, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  for (int r = 1; r < size_; ++r) displ[r] = displ[r - 1] + counts[r - 1];
  std::vector<std::int64_t> all(std::size_t(displ[size_ - 1]) + counts[size_ - 1]);
  MPI_Allgatherv(local.data(), n, MPI_INT64_T, all.data(), counts.data(), displ.data(), MPI_INT64_T,
                 MPI_COMM_WORLD);
  return all;
}

MpiSession::MpiSession(int& argc, char**& argv) {
  int provided = 0;
  // Only the main thread calls MPI (OpenMP regions never do).
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
}
MpiSession::~MpiSession() {
  if (mpi_running()) MPI_Finalize();
}

void abort_run(int code) {
  if (Comm::world().size() > 1) MPI_Abort(MPI_COMM_WORLD, code);
}

bool built_with_mpi() { return true; }

#else  // one process

Comm Comm::world() { return Comm{}; }
void Comm::sum(double*, int) const {}
double Comm::sum(double v) const { return v; }
std::int64_t Comm::sum(std::int64_t v) const { return v; }
double Comm::max(double v) const { return v; }
void Comm::broadcast(double*, int, int) const {}
void Comm::barrier() const {}
void Comm::exchange(const std::vector<int>&, const std::vector<std::vector<double>>&,
                    std::vector<std::vector<double>>&) const {}
void Comm::gather(const std::vector<double>& local, std::vector<std::vector<double>>& all) const {
  all.assign(1, local);
}
void Comm::gather(const std::vector<std::uint8_t>& local,
                  std::vector<std::vector<std::uint8_t>>& all) const {
  all.assign(1, local);
}
std::vector<std::int64_t> Comm::all_gather(const std::vector<std::int64_t>& local) const {
  return local;
}
MpiSession::MpiSession(int&, char**&) {}
MpiSession::~MpiSession() {}
void abort_run(int) {}
bool built_with_mpi() { return false; }

#endif

}  // namespace pdshell
