// Data-parallel training and preparation under mpirun (2 ranks, oversubscribed): the tools run as
// child processes, and their files are compared with those of one process.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "strider/common/fileio.h"
#include "strider/nn/checkpoint.h"
#include "support/test_data.h"

using namespace strider;
namespace fs = std::filesystem;

namespace {

const fs::path kWork = fs::temp_directory_path() / "strider-mpi-test";
const std::string kMpirun = std::string(STRIDER_MPIEXEC) + " --oversubscribe --bind-to none -np ";

int sh(const std::string& command) {
  // CI runs as root, which OpenMPI's mpirun refuses unless told otherwise.
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  INFO(command);
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string golden_takes() {
  std::string list;
  for (const char* n : {"dataset-2_run_normal_001.bvh", "dataset-2_walk-turn-left_normal_001.bvh",
                        "dataset-2_walk_elderly_001.bvh", "dataset-2_walk_normal_013.bvh"})
    list += " " + test::golden(n).string();
  return list;
}

// The clip set of the four golden Bandai takes (22 windows), prepared once.
std::string clips() {
  const auto path = (kWork / "clips.bin").string();
  if (!fs::exists(path)) {
    fs::create_directories(kWork);
    REQUIRE(sh(std::string(STRIDER_MOTION_PREP) + " -q --skeleton bandai -o " + path +
               golden_takes()) == 0);
  }
  return path;
}

// An autoencoder config: the default network, batch 5 (18 training windows: batches of 5, 5, 5
// and 3, so the last one splits 1 + 2 over two ranks), random unpooling and dropout on, so every
// random draw of the layers is shared out.
std::string config(const std::string& name, int epochs, int threads = 1,
                   const std::string& more = "") {
  const auto data = clips(), path = (kWork / (name + ".json")).string();
  std::ofstream(path) << "{\"stage\": \"autoencoder\", \"data\": \"" << data << "\", \"output\": \""
                      << (kWork / (name + ".ckpt")).string() << "\", \"epochs\": " << epochs
                      << ", \"batch\": 5, \"threads\": " << threads
                      << ", \"seed\": 7, \"unpool\": \"random\"" << more << "}";
  return path;
}

std::string train(int ranks, const std::string& config_path, const std::string& extra = "") {
  return (ranks > 0 ? kMpirun + std::to_string(ranks) + " " : std::string()) +
         STRIDER_MOTION_TRAIN + " -q --force --config " + config_path + extra;
}

const char* const kTensors[] = {"ae.enc.weight", "ae.enc.bias", "ae.act.slope", "ae.dec.weight",
                                "ae.dec.bias"};

// The largest difference of any weight between two checkpoints.
double max_difference(const std::string& a, const std::string& b) {
  const auto ca = nn::Checkpoint::load(a), cb = nn::Checkpoint::load(b);
  double worst = 0;
  for (const char* name : kTensors) {
    const auto x = ca.values<float>(name), y = cb.values<float>(name);
    REQUIRE(x.size() == y.size());
    for (std::size_t i = 0; i < x.size(); ++i)
      worst = std::max(worst, std::fabs(double(x[i]) - double(y[i])));
  }
  return worst;
}

bool same_weights(const std::string& a, const std::string& b) {
  const auto ca = nn::Checkpoint::load(a), cb = nn::Checkpoint::load(b);
  for (const char* name : kTensors)
    if (ca.values<float>(name) != cb.values<float>(name)) return false;
  return true;
}

std::string ckpt(const std::string& name) { return (kWork / (name + ".ckpt")).string(); }

}  // namespace

TEST_CASE("2 ranks with a global batch B train the weights of one process with batch B", "[mpi]") {
  // 13 epochs of 4 batches: 52 Adam steps.
  REQUIRE(sh(train(0, config("one", 13))) == 0);
  REQUIRE(sh(train(2, config("two", 13), " --report " + (kWork / "two-report.json").string())) ==
          0);
  const double difference = max_difference(ckpt("one"), ckpt("two"));
  // Only the order of float additions differs (the gradient sums split over two ranks).
  WARN("largest weight difference after 52 steps, 2 ranks vs 1 process: " << difference);
  CHECK(difference < 2e-5);
  // ... while training moved the weights much further than that: an allreduce that summed
  // nothing (each rank stepping on half a batch) would be far off.
  REQUIRE(sh(train(0, config("short", 1))) == 0);
  CHECK(max_difference(ckpt("one"), ckpt("short")) > 100 * 2e-5);
  const auto report = read_text_file((kWork / "two-report.json").string());
  CHECK(report.find("\"layout\": \"2 ranks × 1 thread\"") != std::string::npos);
  // The loss history is the same too, to float precision.
  const auto one = nn::Checkpoint::load(ckpt("one")).meta["history"],
             two = nn::Checkpoint::load(ckpt("two")).meta["history"];
  REQUIRE(one.size() == two.size());
  for (std::size_t e = 0; e < one.size(); ++e) {
    CHECK(two[e]["train"].get<double>() == Approx(one[e]["train"].get<double>()).epsilon(1e-5));
    CHECK(two[e]["validation"].get<double>() ==
          Approx(one[e]["validation"].get<double>()).epsilon(1e-5));
  }

  // A fixed rank and thread count gives the same weights, bit for bit, run after run.
  REQUIRE(sh(train(2, config("again", 13))) == 0);
  CHECK(same_weights(ckpt("two"), ckpt("again")));
}

TEST_CASE("under the denoising objective 2 ranks train the weights of one process", "[mpi]") {
  // Each rank corrupts its own windows, drawing for the whole batch: half of the windows, 5
  // epochs (20 steps), the parts of the last batch of 3 split 1 + 2.
  const std::string denoising = ", \"corrupt_share\": 0.5, \"corrupt_spike_share\": 0.05";
  REQUIRE(sh(train(0, config("denoise-one", 5, 1, denoising))) == 0);
  REQUIRE(sh(train(2, config("denoise-two", 5, 1, denoising))) == 0);
  CHECK(max_difference(ckpt("denoise-one"), ckpt("denoise-two")) < 2e-5);
  REQUIRE(sh(train(0, config("plain", 5))) == 0);
  CHECK(max_difference(ckpt("denoise-one"), ckpt("plain")) > 100 * 2e-5);
}

TEST_CASE("a 2-rank run killed after a checkpoint resumes, on 2 ranks or 1, to an unbroken run",
          "[mpi]") {
  const int epochs = 12;
  REQUIRE(sh(train(2, config("unbroken", epochs))) == 0);
  // The killed run: mpirun is sent SIGKILL's gentler sibling SIGTERM (it then kills its ranks)
  // once the second epoch's checkpoint is written.
  const auto pid_file = (kWork / "pid").string(), csv = ckpt("killed") + ".csv";
  fs::remove(csv);
  REQUIRE(sh(train(2, config("killed", epochs)) + " > /dev/null 2>&1 & echo $! > " + pid_file) ==
          0);
  const auto pid = read_text_file(pid_file);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  auto lines = [&] {
    if (!fs::exists(csv)) return 0L;
    const auto text = read_text_file(csv);
    return long(std::count(text.begin(), text.end(), '\n'));
  };
  while (lines() < 3 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  // mpiexec can exit before its ranks: a rank still alive could write the checkpoint while the
  // resumed run reads it. Wait (10 s at most) until no rank of the killed run is left; the
  // bracket keeps the pattern from matching this shell's own command line.
  sh("kill -TERM " + pid + "; while kill -0 " + pid + " 2>/dev/null; do sleep 0.05; done; " +
     "for i in $(seq 200); do pgrep -f '[m]otion-train.*[k]illed[.]json' > /dev/null || break; " +
     "sleep 0.05; done");
  const int done = nn::Checkpoint::load(ckpt("killed")).meta["epoch"].get<int>();
  INFO("killed after epoch " << done);
  REQUIRE(done >= 2);
  REQUIRE(done < epochs);  // it was killed before the end
  fs::copy_file(ckpt("killed"), ckpt("killed1"), fs::copy_options::overwrite_existing);
  fs::copy_file(csv, ckpt("killed1") + ".csv", fs::copy_options::overwrite_existing);

  REQUIRE(sh(train(2, config("killed", epochs), " --resume")) == 0);
  CHECK(same_weights(ckpt("unbroken"), ckpt("killed")));
  // On another rank count (one process, no mpirun) the sums split differently: the same run to
  // float precision.
  REQUIRE(sh(train(0, config("killed1", epochs), " --resume")) == 0);
  CHECK(max_difference(ckpt("unbroken"), ckpt("killed1")) < 2e-5);
}

TEST_CASE("mpirun -np 2 motion-prep writes the file of one process", "[mpi][prep]") {
  const auto one = (kWork / "prep1.bin").string(), two = (kWork / "prep2.bin").string();
  REQUIRE(sh(std::string(STRIDER_MOTION_PREP) + " -q --force --skeleton bandai -o " + one +
             golden_takes()) == 0);
  REQUIRE(sh(kMpirun + "2 " + STRIDER_MOTION_PREP + " -q --force --skeleton bandai -o " + two +
             golden_takes()) == 0);
  CHECK(read_text_file(one) == read_text_file(two));
}
