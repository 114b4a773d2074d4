#pragma once
// The work farm behind `generate --mpi`: MPI ranks in csgen-mpi (cli/mpi_farm.cpp),
// none in the plain csgen (cli/no_farm.cpp), so that csgen itself never links MPI.


#include "csgen/graph/work_farm.h"
#include "csgen/proofs/verify.h"

namespace csgen::cli {

// The process's MPI farm, opened (MPI initialised) on the first call and
// finalised at exit; ArgumentError naming --mpi in a build without MPI.
WorkFarm& mpi_farm();
// `verify --mpi`: the transitions of one file over the MPI ranks (each reads
// the file; blocks of transitions granted on request by rank 0, which takes
// every one not granted when it reaches it; results gathered on rank 0).
// ArgumentError in a build without MPI.
const proofs::VerifyOptions::Distribution& mpi_verify_distribution();
// This process's rank in the open farm (0 without one): only rank 0 prints.
int farm_rank();
// An error ended this process while a farm with other processes is open:
// end them all with `code` (they would wait for it for ever).
void abort_farm(int code);

}  // namespace csgen::cli
