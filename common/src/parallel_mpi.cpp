// strider_parallel over MPI: the ranks of MPI_COMM_WORLD when an MPI launcher started the
// process, rank 0 of 1 (MPI never initialised) otherwise.
#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "launcher.h"
#include "strider/common/parallel.h"
#include "strider/common/timing.h"

namespace strider::parallel {

namespace {

bool g_joined = false;
int g_rank = 0, g_size = 1;

void check(int status, const char* what) {
  if (status != MPI_SUCCESS) {
    char text[MPI_MAX_ERROR_STRING];
    int length = 0;
    MPI_Error_string(status, text, &length);
    throw std::runtime_error(std::string(what) + ": " + std::string(text, std::size_t(length)));
  }
}

// MPI counts are int: larger buffers go in pieces.
constexpr std::size_t kPiece = std::size_t(1) << 30;

template <class T>
void sum_in_pieces(T* data, std::size_t count, MPI_Datatype type) {
  if (g_size == 1) return;
  for (std::size_t from = 0; from < count; from += kPiece) {
    const int n = int(std::min(kPiece, count - from));
    check(MPI_Allreduce(MPI_IN_PLACE, data + from, n, type, MPI_SUM, MPI_COMM_WORLD),
          "MPI_Allreduce");
  }
}

}  // namespace

bool built_with_mpi() { return true; }

void start(int* argc, char*** argv) {
  if (g_joined || !started_by_mpi_launcher()) return;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    int provided = 0;
    check(MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  }
  g_joined = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
}

void stop() {
  if (!g_joined) return;
  g_joined = false;
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (!finalised) MPI_Finalize();
}

void abort_all(int code) {
  if (g_joined && g_size > 1) MPI_Abort(MPI_COMM_WORLD, code);
}

int rank() { return g_rank; }
int size() { return g_size; }

void sum(float* data, std::size_t count) { sum_in_pieces(data, count, MPI_FLOAT); }
void sum(double* data, std::size_t count) { sum_in_pieces(data, count, MPI_DOUBLE); }

double sum_ms(std::size_t floats, int repeats) {
  if (g_size == 1) return 0;
  std::vector<float> buffer(floats, 1.0f);
  std::vector<double> times;
  for (int i = 0; i < repeats + 2; ++i) {
    MPI_Barrier(MPI_COMM_WORLD);
    const Stopwatch watch;
    sum(buffer.data(), buffer.size());
    if (i >= 2) times.push_back(watch.elapsed_ms());
  }
  // Every rank reports rank 0's median.
  double ms = median(times);
  MPI_Bcast(&ms, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return ms;
}

std::vector<std::string> gather(const std::string& bytes) {
  if (g_size == 1) return {bytes};
  constexpr int kSizeTag = 1, kDataTag = 2;
  if (g_rank != 0) {
    const std::uint64_t n = bytes.size();
    check(MPI_Send(&n, 1, MPI_UINT64_T, 0, kSizeTag, MPI_COMM_WORLD), "MPI_Send");
    for (std::size_t from = 0; from < bytes.size(); from += kPiece)
      check(MPI_Send(bytes.data() + from, int(std::min(kPiece, bytes.size() - from)), MPI_BYTE, 0,
                     kDataTag, MPI_COMM_WORLD),
            "MPI_Send");
    return {};
  }
  std::vector<std::string> all(static_cast<std::size_t>(g_size));
  all[0] = bytes;
  for (int r = 1; r < g_size; ++r) {
    std::uint64_t n = 0;
    check(MPI_Recv(&n, 1, MPI_UINT64_T, r, kSizeTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
          "MPI_Recv");
    std::string& in = all[std::size_t(r)];
    in.resize(std::size_t(n));
    for (std::size_t from = 0; from < in.size(); from += kPiece)
      check(MPI_Recv(in.data() + from, int(std::min(kPiece, in.size() - from)), MPI_BYTE, r,
                     kDataTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
            "MPI_Recv");
  }
  return all;
}

}  // namespace strider::parallel
