// The processes of this run (common/processes.hpp), set up once by main(): the MPI ranks
// when pinpoint was built with MPI and started by an MPI launcher (mpirun, srun), else
// this process alone. eval and train split their work over them; every other subcommand
// runs in one process and is refused under a launcher with more than one rank.
#pragma once

#include "common/processes.hpp"

namespace pinpoint {

void start_processes(int* argc, char*** argv);
Processes& processes();
// The exit status of main(): with more than one rank a failure ends every rank
// (MPI_Abort: the others may be waiting in a collective); else MPI is finalised.
int end_processes(int exit_code);
// " (rank R of N)" for messages when there is more than one rank, else "".
const char* rank_suffix();

}  // namespace pinpoint
