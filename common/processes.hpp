// common/processes.hpp - the processes of one run (the ranks of `mpirun -np N`, or this
// process alone) as the data-parallel code sees them: which one this is, how many there
// are, and one collective operation, all_gather. No MPI here: common/mpi_processes implements it
// with MPI, SingleProcess without; the eval split, the trainer and the PPO updater only
// see this interface, so they build and test without MPI.
//
// Why all_gather and no reduction: every result the ranks combine is added up by each
// rank itself, in a fixed order, from the gathered pieces (MPI_Allreduce leaves the order
// of its float additions to the library), so that the sums are the same bits on every
// rank and the same as one process adding the same pieces.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace pinpoint {

class Processes {
 public:
  virtual ~Processes() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Collective: every process gives its bytes and receives every process's, in rank order.
  virtual std::vector<std::string> all_gather(const std::string& mine) = 0;
  // The process that writes the run's files and prints.
  bool writer() const { return rank() == 0; }
  // Collective: returns when every process has reached it.
  void barrier() { (void)all_gather(std::string()); }
};

// This process alone (no MPI): all_gather returns what it was given.
class SingleProcess final : public Processes {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::vector<std::string> all_gather(const std::string& mine) override { return {mine}; }
};

// The share [first, last) of items 0 .. n-1 that process `rank` of `size` takes:
// contiguous blocks in rank order (so gathered pieces joined in rank order are the items
// in order), sizes differing by at most one.
inline std::pair<std::size_t, std::size_t> rank_share(std::size_t n, int rank, int size) {
  const std::size_t r = static_cast<std::size_t>(rank), s = static_cast<std::size_t>(size);
  return {n * r / s, n * (r + 1) / s};
}

}  // namespace pinpoint
