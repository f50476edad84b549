#pragma once
// The processes of one run, for data parallelism over MPI (training and preparation). In a build
// with STRIDER_MPI, a process started by an MPI launcher (mpirun, mpiexec, srun) is one rank of
// MPI_COMM_WORLD; any other process, and every process of a build without MPI, is rank 0 of 1,
// never initialises MPI and runs exactly as it does alone. Only the calling (main) thread may
// use these functions; the collective ones (sum, gather) must be called by every rank in the
// same order.
#include <cstddef>
#include <string>
#include <vector>

namespace strider::parallel {

// Whether this build has MPI (the CMake option STRIDER_MPI).
bool built_with_mpi();

// Joins the launcher's ranks when the process was started by an MPI launcher; otherwise does
// nothing. Idempotent. Throws std::runtime_error when an MPI launcher started the process but
// the build has no MPI (each process would do the whole work and write the same files).
void start(int* argc, char*** argv);
// Leaves MPI (MPI_Finalize) when start() joined it; idempotent.
void stop();
// Ends every rank of the run at once with `code` (MPI_Abort), when more than one runs; returns
// otherwise. For an error on one rank that the others, waiting in a collective, never see.
void abort_all(int code);

int rank();  // 0 .. size() - 1
int size();  // the number of ranks (1 without a launcher)

// In place, every rank's `data` becomes the element-wise sum over the ranks (MPI_Allreduce).
void sum(float* data, std::size_t count);
void sum(double* data, std::size_t count);

// Rank 0 receives every rank's `bytes`, in rank order (its own first); the other ranks get an
// empty vector. Any size (sent in pieces below MPI's 2 GiB count limit).
std::vector<std::string> gather(const std::string& bytes);

// The median milliseconds of `repeats` sums (allreduce) of `floats` floats over all the ranks,
// after two untimed ones, with the ranks lined up (a barrier) before each: the communication
// cost of one training step's gradient sum. Collective; 0 for one rank.
double sum_ms(std::size_t floats, int repeats);

// "2 ranks × 1 thread", "1 rank × 2 threads": how the run is laid out, for logs and reports.
std::string layout(int ranks, int threads);

}  // namespace strider::parallel
