// The communication term of the MPI scaling model (docs/results.md): the wall time of one
// all_gather (common/mpi_processes) per piece size, median of 30, on every rank at once. Run under
// the launcher: mpirun -np 2 build/release/bench/bench_mpi. The sizes: a state-mode and an
// image-mode gradient of one shard, an image-mode rollout share of 10 episodes.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "common/mpi_processes.hpp"

int main(int argc, char** argv) {
  pinpoint::dist::MpiProcesses p(&argc, &argv);
  for (const std::size_t bytes : {std::size_t{1} << 10, std::size_t{64} << 10, std::size_t{512} << 10,
                                  std::size_t{4} << 20, std::size_t{16} << 20}) {
    const std::string mine(bytes, static_cast<char>(p.rank()));
    std::vector<double> t;
    for (int i = 0; i < 31; ++i) {
      p.barrier();
      const auto t0 = std::chrono::steady_clock::now();
      const std::vector<std::string> all = p.all_gather(mine);
      t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      if (all.size() != static_cast<std::size_t>(p.size())) return 1;
    }
    std::sort(t.begin() + 1, t.end());  // the first is warm-up
    const double median = t[1 + t.size() / 2 - 1];
    if (p.writer()) {
      std::printf("all_gather %8zu bytes per rank over %d ranks: median %.3f ms (%.0f MB/s received per rank)\n", bytes,
                  p.size(), 1e3 * median, static_cast<double>(bytes) * (p.size() - 1) / median / 1e6);
    }
  }
  return 0;
}
