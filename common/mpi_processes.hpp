// common/mpi_processes.hpp - common/processes.hpp over MPI (MPI_COMM_WORLD): the
// one module that includes mpi.h, built only when CMake finds MPI (PINPOINT_HAVE_MPI).
// The constructor initialises MPI (threads allowed, MPI called from the main thread only:
// the workers never communicate), the destructor finalises it. A process that fails
// calls abort(), which ends every rank of the run (a peer waiting in a collective would
// otherwise wait for ever); a rank that is killed is noticed by mpirun, which ends the
// others and names the rank.
#pragma once

#include <string>
#include <vector>

#include "common/processes.hpp"

namespace pinpoint::dist {

class MpiProcesses final : public Processes {
 public:
  MpiProcesses(int* argc, char*** argv);
  ~MpiProcesses() override;
  MpiProcesses(const MpiProcesses&) = delete;
  MpiProcesses& operator=(const MpiProcesses&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::vector<std::string> all_gather(const std::string& mine) override;
  [[noreturn]] void abort(int exit_code);

 private:
  int rank_ = 0, size_ = 1;
};

// True when this process was started by an MPI launcher (mpirun, mpiexec, srun with
// PMI/PMIx): only then is MPI initialised, so that a plain run never touches it.
bool launched_by_mpi();

}  // namespace pinpoint::dist
