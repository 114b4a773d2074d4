// The plain csgen: no MPI (csgen-mpi links cli/mpi_farm.cpp instead).
#include "commands.h"
#include "farm.h"

namespace csgen::cli {

WorkFarm& mpi_farm() {
  throw ArgumentError("--mpi", "this csgen was built without MPI: run csgen-mpi under mpirun (cmake -DCSGEN_MPI=ON)");
}
int farm_rank() { return 0; }
void abort_farm(int) {}

}  // namespace csgen::cli
