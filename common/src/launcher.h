#pragma once
// Whether an MPI launcher started this process: the environment variables that OpenMPI's mpirun,
// MPICH's and Intel MPI's hydra, PMIx and Slurm's srun give each rank.
#include <cstdlib>

namespace strider::parallel {

inline bool started_by_mpi_launcher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"}) {
    const char* v = std::getenv(name);
    if (v && *v) return true;
  }
  return false;
}

}  // namespace strider::parallel
