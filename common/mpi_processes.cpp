#include "common/mpi_processes.hpp"

#include <mpi.h>

#include <cstdint>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace pinpoint::dist {

namespace {
void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}
}  // namespace

MpiProcesses::MpiProcesses(int* argc, char*** argv) {
  int provided = 0;
  // FUNNELED: the rollout and update threads never call MPI, the main thread does.
  check(MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
  check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
}

MpiProcesses::~MpiProcesses() { MPI_Finalize(); }

std::vector<std::string> MpiProcesses::all_gather(const std::string& mine) {
  // Sizes first (64-bit), then the bytes in one MPI_Allgatherv: data movement only, so
  // every rank receives the same bytes.
  const std::uint64_t n = mine.size();
  std::vector<std::uint64_t> sizes(static_cast<std::size_t>(size_));
  check(MPI_Allgather(&n, 1, MPI_UINT64_T, sizes.data(), 1, MPI_UINT64_T, MPI_COMM_WORLD), "MPI_Allgather");
  std::vector<int> counts(sizes.size()), displs(sizes.size());
  std::uint64_t total = 0;
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    if (sizes[r] > static_cast<std::uint64_t>(std::numeric_limits<int>::max()) - total) {
      throw std::runtime_error("MPI all_gather: more than 2 GiB in one exchange (rank " + std::to_string(r) +
                               " gives " + std::to_string(sizes[r]) + " bytes)");
    }
    counts[r] = static_cast<int>(sizes[r]);
    displs[r] = static_cast<int>(total);
    total += sizes[r];
  }
  std::string all(total, '\0');
  check(MPI_Allgatherv(mine.data(), static_cast<int>(n), MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE,
                       MPI_COMM_WORLD),
        "MPI_Allgatherv");
  std::vector<std::string> out(sizes.size());
  for (std::size_t r = 0; r < sizes.size(); ++r) out[r] = all.substr(static_cast<std::size_t>(displs[r]), sizes[r]);
  return out;
}

void MpiProcesses::abort(int exit_code) {
  MPI_Abort(MPI_COMM_WORLD, exit_code);
  std::_Exit(exit_code);  // not reached: MPI_Abort does not return
}

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(v) != nullptr) return true;
  }
  return false;
}

}  // namespace pinpoint::dist
