// The processes of a distributed run (MPI) behind a small interface. Built without MPI
// (PDSHELL_ENABLE_MPI=OFF, the default) or run as one process, every operation is the identity,
// so the solvers keep one code path and no MPI header is needed outside comm.cpp.
#pragma once
#include <cstdint>
#include <vector>

namespace pdshell {

class Comm {
 public:
  // All processes of the run (MPI_COMM_WORLD once MpiSession started it; else one process).
  static Comm world();
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }

  // Sums / maxima over the processes, in place (every process gets the result).
  void sum(double* v, int n) const;
  double sum(double v) const;
  std::int64_t sum(std::int64_t v) const;
  double max(double v) const;
  void broadcast(double* v, int n, int root = 0) const;
  void barrier() const;

  // Point-to-point exchange with a set of peers: send[i] goes to peers[i] and recv[i] (already
  // sized) is filled from it. Every peer lists this process as well, with matching sizes.
  void exchange(const std::vector<int>& peers, const std::vector<std::vector<double>>& send,
                std::vector<std::vector<double>>& recv) const;
  // Gathers each process's `local` on `root`: all[r] = process r's data (root only).
  void gather(const std::vector<double>& local, std::vector<std::vector<double>>& all) const;
  void gather(const std::vector<std::uint8_t>& local,
              std::vector<std::vector<std::uint8_t>>& all) const;
  // Every process gets the concatenation of every process's `local`, in rank order.
  std::vector<std::int64_t> all_gather(const std::vector<std::int64_t>& local) const;

  // This process's communication so far (counted when distributed): point-to-point exchange
  // rounds, the messages and bytes it sent in them, and reductions (sums and maxima). The
  // explicit solver reports them per step (docs/cluster.md, communication model).
  struct Traffic {
    std::int64_t exchanges = 0, messages = 0, bytes = 0, reductions = 0;
  };
  static Traffic traffic();

 private:
  int rank_ = 0, size_ = 1;
};

// Starts MPI for the lifetime of the object when built with it (no-op otherwise).
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

// Ends every process of the run with `code` (MPI_Abort); returns normally when not distributed.
void abort_run(int code);

// Whether this build can run distributed (PDSHELL_ENABLE_MPI).
bool built_with_mpi();

}  // namespace pdshell
