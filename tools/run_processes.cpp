#include "run_processes.hpp"

#include <memory>
#include <string>

#ifdef PINPOINT_HAVE_MPI
#include "common/mpi_processes.hpp"
#endif

namespace pinpoint {

namespace {
SingleProcess g_single;
#ifdef PINPOINT_HAVE_MPI
std::unique_ptr<dist::MpiProcesses> g_mpi;
#endif
std::string g_suffix;
}  // namespace

void start_processes(int* argc, char*** argv) {
#ifdef PINPOINT_HAVE_MPI
  if (dist::launched_by_mpi()) g_mpi = std::make_unique<dist::MpiProcesses>(argc, argv);
#else
  (void)argc;
  (void)argv;
#endif
  const Processes& p = processes();
  if (p.size() > 1) g_suffix = " (rank " + std::to_string(p.rank()) + " of " + std::to_string(p.size()) + ")";
}

Processes& processes() {
#ifdef PINPOINT_HAVE_MPI
  if (g_mpi) return *g_mpi;
#endif
  return g_single;
}

int end_processes(int exit_code) {
#ifdef PINPOINT_HAVE_MPI
  if (g_mpi) {
    if (exit_code != 0 && g_mpi->size() > 1) g_mpi->abort(exit_code);
    g_mpi.reset();
  }
#endif
  return exit_code;
}

const char* rank_suffix() { return g_suffix.c_str(); }

}  // namespace pinpoint
