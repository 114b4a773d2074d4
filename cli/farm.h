#pragma once
// The work farm behind `generate --mpi`: MPI ranks in csgen-mpi (cli/mpi_farm.cpp),
// none in the plain csgen (cli/no_farm.cpp), so that csgen itself never links MPI.


#include "csgen/graph/work_farm.h"

namespace csgen::cli {

// The process's MPI farm, opened (MPI initialised) on the first call and
// finalised at exit; ArgumentError naming --mpi in a build without MPI.
WorkFarm& mpi_farm();
// This process's rank in the open farm (0 without one): only rank 0 prints.
int farm_rank();
// An error ended this process while a farm with other processes is open:
// end them all with `code` (they would wait for it for ever).
void abort_farm(int code);

}  // namespace csgen::cli
