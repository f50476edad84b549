// strider_parallel without MPI: one process, rank 0 of 1.
#include <cstdlib>
#include <stdexcept>

#include "launcher.h"
#include "strider/common/parallel.h"

namespace strider::parallel {

bool built_with_mpi() { return false; }

void start(int*, char***) {
  if (started_by_mpi_launcher())
    throw std::runtime_error(
        "started by an MPI launcher, but this build has no MPI: every process would do the whole "
        "work; install libopenmpi-dev and configure with -DSTRIDER_MPI=ON, or run without mpirun");
}
void stop() {}
void abort_all(int) {}
int rank() { return 0; }
int size() { return 1; }
void sum(float*, std::size_t) {}
void sum(double*, std::size_t) {}
std::vector<std::string> gather(const std::string& bytes) { return {bytes}; }
double sum_ms(std::size_t, int) { return 0; }

}  // namespace strider::parallel
