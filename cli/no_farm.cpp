// The plain csgen: no MPI (csgen-mpi links cli/mpi_farm.cpp instead).
#include "commands.h"
#include "farm.h"

namespace csgen::cli {
namespace {
[[noreturn]] void no_mpi() {
  throw ArgumentError("--mpi", "this csgen was built without MPI: run csgen-mpi under mpirun (cmake -DCSGEN_MPI=ON)");
}
}  // namespace

WorkFarm& mpi_farm() { no_mpi(); }
const proofs::VerifyOptions::Distribution& mpi_verify_distribution() { no_mpi(); }
int farm_rank() { return 0; }
void abort_farm(int) {}

}  // namespace csgen::cli
