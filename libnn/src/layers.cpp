#include "strider/nn/layers.h"

#include <omp.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

namespace strider::nn {

namespace {

int g_threads = 1;
BatchShard g_shard;

template <class T>
using RowMat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <class T>
using MatMap = Eigen::Map<RowMat<T>>;
template <class T>
using ConstMatMap = Eigen::Map<const RowMat<T>>;
template <class T>
using ConstVecMap = Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, 1>>;

// col[(c * width + k) * F + t] = x[c * F + t + k - left], zero outside 0..F-1.
template <class T>
void im2col(const T* x, int channels, int frames, int width, int left, T* col) {
  for (int c = 0; c < channels; ++c) {
    const T* src = x + std::size_t(c) * frames;
    for (int k = 0; k < width; ++k) {
      T* row = col + (std::size_t(c) * width + k) * frames;
      const int shift = k - left;
      const int t0 = std::max(0, -shift), t1 = std::min(frames, frames - shift);
      if (t1 <= t0) {
        std::fill(row, row + frames, T(0));
        continue;
      }
      std::fill(row, row + t0, T(0));
      std::copy(src + t0 + shift, src + t1 + shift, row + t0);
      std::fill(row + t1, row + frames, T(0));
    }
  }
}

// Runs body(b, thread) for every sample over OpenMP threads (static schedule: each thread
// always gets the same samples). Used when the batch can feed every thread.
template <class F>
void for_each_sample(int batch, F&& body) {
#pragma omp parallel for schedule(static) num_threads(g_threads)
  for (int b = 0; b < batch; ++b) body(b, omp_get_thread_num());
}

// Runs body(r0, r1) over `rows` split into one contiguous block per thread: how a batch
// smaller than the thread count still uses every core (each thread owns its output rows).
template <class F>
void split_rows(int rows, F&& body) {
  if (g_threads == 1) {
    body(0, rows);
    return;
  }
#pragma omp parallel num_threads(g_threads)
  {
    const int n = omp_get_num_threads(), t = omp_get_thread_num();
    const int r0 = int(std::int64_t(rows) * t / n), r1 = int(std::int64_t(rows) * (t + 1) / n);
    if (r1 > r0) body(r0, r1);
  }
}

// Sum in a fixed order: Eigen's vectorised sum associates differently with the address's
// alignment, which would make results depend on where a buffer happens to be allocated.
template <class T>
T row_sum(const T* x, int n) {
  T s = 0;
  for (int i = 0; i < n; ++i) s += x[i];
  return s;
}

// One sample per thread at a time when the batch splits evenly over the threads (or is so large
// that the remainder hardly matters); otherwise, e.g. 3 windows on 2 threads, one thread would
// wait a third of the time, and splitting each product's rows keeps both busy.
bool batch_parallel(int batch) {
  return g_threads > 1 && batch >= g_threads && (batch % g_threads == 0 || batch >= 4 * g_threads);
}

void check_shape(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("tensor shape mismatch in ") + what);
}

// The values of the whole batch before and after a tensor of `batch` samples of `per` values each
// under the current shard (none without a shard).
struct Extent {
  std::size_t before = 0, after = 0;
};
Extent shard_extent(int batch, std::size_t per) {
  if (g_shard.total == 0) return {};
  if (g_shard.first < 0 || batch < 0 || g_shard.first + batch > g_shard.total)
    throw std::invalid_argument(
        "a batch of " + std::to_string(batch) + " samples does not fit its shard (from sample " +
        std::to_string(g_shard.first) + " of " + std::to_string(g_shard.total) + ")");
  return {std::size_t(g_shard.first) * per,
          std::size_t(g_shard.total - g_shard.first - batch) * per};
}

void skip_draws(Rng& rng, std::size_t draws) {
  for (std::size_t i = 0; i < draws; ++i) rng.next_u64();
}

}  // namespace

void set_batch_shard(BatchShard shard) { g_shard = shard; }
BatchShard batch_shard() { return g_shard; }

// How many threads (the calling one included, at most n) this process can run at once, each
// with the default stack as OpenMP's workers have: a limit on the address space (ulimit -v) or
// on processes stops thread creation far below what --threads accepts, and libgomp then exits
// with a message of its own that names no option.
int startable_threads(int n) {
  std::mutex m;
  std::condition_variable released;
  bool go = false;
  std::vector<std::thread> started;
  started.reserve(std::size_t(n));
  try {
    for (int i = 1; i < n; ++i)
      started.emplace_back([&] {
        std::unique_lock<std::mutex> lock(m);
        released.wait(lock, [&] { return go; });
      });
  } catch (const std::system_error&) {
  }
  {
    std::lock_guard<std::mutex> lock(m);
    go = true;
  }
  released.notify_all();
  for (auto& t : started) t.join();
  return int(started.size()) + 1;
}

void set_threads(int n) {
  // More threads than cores are checked once per count: a count the process cannot start is
  // refused here, naming the option, rather than by libgomp's exit.
  static int checked = 0;
  if (n > 1 && n > int(std::thread::hardware_concurrency()) && n != checked) {
    const int can = startable_threads(n);
    if (can < n)
      throw std::runtime_error("--threads " + std::to_string(n) + ": this process can start only " +
                               std::to_string(can) +
                               " threads at once (its address-space or process limit); give "
                               "--threads " +
                               std::to_string(can) + " or fewer");
    checked = n;
  }
  g_threads = std::max(1, n);
  omp_set_num_threads(g_threads);
  // Eigen never threads a product itself: the layers split the work (see split_rows), which
  // keeps every result independent of Eigen's blocking and of other load on the machine.
  Eigen::setNbThreads(1);
}
int threads() { return g_threads; }

// ---------------------------------------------------------------------------------- Conv1d

template <class T>
Conv1d<T>::Conv1d(const std::string& name, int in_channels, int out_channels, int width)
    : weight(name + ".weight", {out_channels, in_channels, width}),
      bias(name + ".bias", {out_channels}),
      in_(in_channels),
      out_(out_channels),
      width_(width),
      left_((width - 1) / 2) {}

template <class T>
typename Conv1d<T>::Scratch& Conv1d<T>::scratch(int thread, std::size_t col_size,
                                                bool weight_grads) {
  if (scratch_.size() < std::size_t(g_threads)) scratch_.resize(std::size_t(g_threads));
  Scratch& s = scratch_[thread];
  if (s.col.size() < col_size) s.col.resize(col_size);
  if (weight_grads && s.dw.size() != weight.size()) {
    s.dw.assign(weight.size(), T(0));
    s.db.assign(bias.size(), T(0));
  }
  return s;
}

template <class T>
void Conv1d<T>::init(Rng& rng) {
  const double limit = std::sqrt(6.0 / (double(in_ + out_) * width_));
  for (auto& w : weight.value) w = T(rng.uniform(-limit, limit));
  std::fill(bias.value.begin(), bias.value.end(), T(0));
}

template <class T>
void Conv1d<T>::forward(const Tensor<T>& x, Tensor<T>& y) {
  check_shape(x.channels == in_, "Conv1d::forward");
  const int B = x.batch, F = x.frames, K = width_;
  y.reshape(B, out_, F);
  const std::size_t col_size = std::size_t(in_) * K * F;
  for (int t = 0; t < (batch_parallel(B) ? g_threads : 1); ++t) scratch(t, col_size, false);
  const ConstMatMap<T> W(weight.value.data(), out_, in_ * K);
  const ConstVecMap<T> bias_v(bias.value.data(), out_);
  auto rows = [&](int b, const T* col, int r0, int r1) {
    MatMap<T> Y(y.sample(b), out_, F);
    Y.middleRows(r0, r1 - r0).noalias() =
        W.middleRows(r0, r1 - r0) * ConstMatMap<T>(col, in_ * K, F);
    Y.middleRows(r0, r1 - r0).colwise() += bias_v.segment(r0, r1 - r0);
  };
  if (batch_parallel(B)) {
    for_each_sample(B, [&](int b, int thread) {
      T* col = scratch_[thread].col.data();
      im2col(x.sample(b), in_, F, K, left_, col);
      rows(b, col, 0, out_);
    });
    return;
  }
  T* col = scratch_[0].col.data();
  for (int b = 0; b < B; ++b) {
    im2col(x.sample(b), in_, F, K, left_, col);
    split_rows(out_, [&](int r0, int r1) { rows(b, col, r0, r1); });
  }
}

template <class T>
void Conv1d<T>::backward(const Tensor<T>& x, const Tensor<T>& dy, Tensor<T>* dx) {
  check_shape(
      x.channels == in_ && dy.channels == out_ && dy.batch == x.batch && dy.frames == x.frames,
      "Conv1d::backward");
  if (dx) check_shape(dx->same_shape(x), "Conv1d::backward (dx)");
  const int B = x.batch, F = x.frames, K = width_;
  const bool weight_grads = !weight.frozen;
  if (!weight_grads && !dx) return;
  if (dx) {
    // flipped[c, o*K + k'] = W[o, c, K-1-k']: the input gradient is a "same" convolution of dy
    // with these weights and left padding K-1-left.
    flipped_.resize(weight.size());
    for (int o = 0; o < out_; ++o)
      for (int c = 0; c < in_; ++c)
        for (int k = 0; k < K; ++k)
          flipped_[(std::size_t(c) * out_ + o) * K + k] =
              weight.value[(std::size_t(o) * in_ + c) * K + (K - 1 - k)];
  }
  const bool parallel = batch_parallel(B);
  const int used = parallel ? g_threads : 1;
  const std::size_t col_size = std::size_t(std::max(in_, out_)) * K * F;
  for (int t = 0; t < used; ++t) scratch(t, col_size, weight_grads && parallel);
  const ConstMatMap<T> Wf(flipped_.data(), in_, out_ * K);
  if (!parallel) {
    // One sample at a time, the rows of each product split over the threads.
    T* col = scratch_[0].col.data();
    for (int b = 0; b < B; ++b) {
      const ConstMatMap<T> dY(dy.sample(b), out_, F);
      if (weight_grads) {
        im2col(x.sample(b), in_, F, K, left_, col);
        const ConstMatMap<T> c(col, in_ * K, F);
        MatMap<T> dW(weight.grad.data(), out_, in_ * K);
        split_rows(out_, [&](int r0, int r1) {
          dW.middleRows(r0, r1 - r0).noalias() += dY.middleRows(r0, r1 - r0) * c.transpose();
          for (int o = r0; o < r1; ++o)
            bias.grad[o] += row_sum(dy.sample(b) + std::size_t(o) * F, F);
        });
      }
      if (dx) {
        im2col(dy.sample(b), out_, F, K, K - 1 - left_, col);
        const ConstMatMap<T> c(col, out_ * K, F);
        MatMap<T> dX(dx->sample(b), in_, F);
        split_rows(in_, [&](int r0, int r1) {
          dX.middleRows(r0, r1 - r0).noalias() += Wf.middleRows(r0, r1 - r0) * c;
        });
      }
    }
    return;
  }
  for_each_sample(B, [&](int b, int thread) {
    Scratch& s = scratch_[thread];
    const ConstMatMap<T> dY(dy.sample(b), out_, F);
    if (weight_grads) {
      im2col(x.sample(b), in_, F, K, left_, s.col.data());
      const ConstMatMap<T> col(s.col.data(), in_ * K, F);
      MatMap<T> dW(s.dw.data(), out_, in_ * K);
      dW.noalias() += dY * col.transpose();
      for (int o = 0; o < out_; ++o) s.db[o] += row_sum(dy.sample(b) + std::size_t(o) * F, F);
    }
    if (dx) {
      im2col(dy.sample(b), out_, F, K, K - 1 - left_, s.col.data());
      MatMap<T> dX(dx->sample(b), in_, F);
      dX.noalias() += Wf * ConstMatMap<T>(s.col.data(), out_ * K, F);
    }
  });
  if (weight_grads) {
    // Reduce in thread order, so the sums are the same on every run with this thread count.
    for (int t = 0; t < used; ++t) {
      Scratch& s = scratch_[t];
      for (std::size_t i = 0; i < s.dw.size(); ++i) weight.grad[i] += s.dw[i];
      for (std::size_t i = 0; i < s.db.size(); ++i) bias.grad[i] += s.db[i];
      std::fill(s.dw.begin(), s.dw.end(), T(0));
      std::fill(s.db.begin(), s.db.end(), T(0));
    }
  }
}

// -------------------------------------------------------------------------------- MaxPool2

template <class T>
void MaxPool2<T>::forward(const Tensor<T>& x, Tensor<T>& y) {
  check_shape(x.frames % 2 == 0, "MaxPool2::forward (odd frame count)");
  const int half = x.frames / 2;
  y.reshape(x.batch, x.channels, half);
  argmax_.resize(y.size());
  const T* in = x.data.data();
  T* out = y.data.data();
  for (std::size_t i = 0; i < y.size(); ++i) {
    const T a = in[2 * i], b = in[2 * i + 1];
    const bool second = b > a;
    argmax_[i] = second;
    out[i] = second ? b : a;
  }
}

template <class T>
void MaxPool2<T>::backward(const Tensor<T>& dy, Tensor<T>* dx) {
  if (!dx) return;
  check_shape(dx->size() == 2 * dy.size() && argmax_.size() == dy.size(), "MaxPool2::backward");
  T* g = dx->data.data();
  for (std::size_t i = 0; i < dy.size(); ++i) g[2 * i + argmax_[i]] += dy.data[i];
}

// --------------------------------------------------------------------------------- Unpool2

template <class T>
void Unpool2<T>::forward(const Tensor<T>& h, Tensor<T>& y, Rng& rng) {
  y.reshape(h.batch, h.channels, 2 * h.frames);
  T* out = y.data.data();
  if (mode_ == UnpoolMode::Repeat) {
    for (std::size_t i = 0; i < h.size(); ++i) out[2 * i] = out[2 * i + 1] = h.data[i];
    return;
  }
  slot_.resize(h.size());
  const Extent shard = shard_extent(h.batch, std::size_t(h.channels) * h.frames);
  skip_draws(rng, shard.before);
  for (std::size_t i = 0; i < h.size(); ++i) {
    const int s = int(rng.next_u64() >> 63);
    slot_[i] = std::uint8_t(s);
    out[2 * i + s] = h.data[i];
    out[2 * i + 1 - s] = T(0);
  }
  skip_draws(rng, shard.after);
}

template <class T>
void Unpool2<T>::backward(const Tensor<T>& dy, Tensor<T>* dh) {
  if (!dh) return;
  check_shape(dy.size() == 2 * dh->size(), "Unpool2::backward");
  T* g = dh->data.data();
  if (mode_ == UnpoolMode::Repeat) {
    for (std::size_t i = 0; i < dh->size(); ++i) g[i] += dy.data[2 * i] + dy.data[2 * i + 1];
  } else {
    for (std::size_t i = 0; i < dh->size(); ++i) g[i] += dy.data[2 * i + slot_[i]];
  }
}

// ------------------------------------------------------------------------------ activations

template <class T>
void ReLU<T>::forward(const Tensor<T>& x, Tensor<T>& y) {
  y.reshape(x.batch, x.channels, x.frames);
  for (std::size_t i = 0; i < x.size(); ++i) y.data[i] = x.data[i] > T(0) ? x.data[i] : T(0);
}

template <class T>
void ReLU<T>::backward(const Tensor<T>& x, const Tensor<T>& dy, Tensor<T>* dx) {
  if (!dx) return;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x.data[i] > T(0)) dx->data[i] += dy.data[i];
}

template <class T>
PReLU<T>::PReLU(const std::string& name, int channels) : slope(name + ".slope", {channels}) {
  init();
}

template <class T>
void PReLU<T>::forward(const Tensor<T>& x, Tensor<T>& y) {
  check_shape(x.channels == int(slope.size()), "PReLU::forward");
  y.reshape(x.batch, x.channels, x.frames);
  for (int b = 0; b < x.batch; ++b)
    for (int c = 0; c < x.channels; ++c) {
      const T a = slope.value[c];
      const T* in = x.data.data() + (std::size_t(b) * x.channels + c) * x.frames;
      T* out = y.data.data() + (std::size_t(b) * x.channels + c) * x.frames;
      for (int t = 0; t < x.frames; ++t) out[t] = in[t] > T(0) ? in[t] : a * in[t];
    }
}

template <class T>
void PReLU<T>::backward(const Tensor<T>& x, const Tensor<T>& dy, Tensor<T>* dx) {
  for (int b = 0; b < x.batch; ++b)
    for (int c = 0; c < x.channels; ++c) {
      const T a = slope.value[c];
      const std::size_t base = (std::size_t(b) * x.channels + c) * x.frames;
      const T* in = x.data.data() + base;
      const T* g = dy.data.data() + base;
      T da = 0;
      for (int t = 0; t < x.frames; ++t)
        if (!(in[t] > T(0))) da += g[t] * in[t];
      if (!slope.frozen) slope.grad[c] += da;
      if (dx) {
        T* out = dx->data.data() + base;
        for (int t = 0; t < x.frames; ++t) out[t] += in[t] > T(0) ? g[t] : a * g[t];
      }
    }
}

// --------------------------------------------------------------------------------- Dropout

template <class T>
void Dropout<T>::forward(const Tensor<T>& x, Tensor<T>& y, bool train, Rng& rng) {
  y.reshape(x.batch, x.channels, x.frames);
  active_ = train && p_ > 0;
  if (!active_) {
    std::copy(x.data.begin(), x.data.end(), y.data.begin());
    return;
  }
  mask_.resize(x.size());
  const T keep = T(1.0 / (1.0 - p_));
  // Draw in 24-bit steps: two draws per 64-bit number, the same stream for float and double.
  // Value g of the whole batch takes the high half of number g / 2 when g is even, the low half
  // when odd.
  const auto threshold = std::uint64_t(p_ * double(1u << 24));
  const Extent shard = shard_extent(x.batch, std::size_t(x.channels) * x.frames);
  const std::size_t start = shard.before, end = start + x.size(), all = end + shard.after;
  skip_draws(rng, start / 2);
  std::uint64_t r = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const std::size_t g = start + i;
    if (g % 2 == 0 || i == 0) r = rng.next_u64();
    const std::uint64_t bits = g % 2 == 0 ? r >> 40 : (r >> 16) & 0xffffff;
    mask_[i] = bits >= threshold ? keep : T(0);
  }
  skip_draws(rng, (all + 1) / 2 - (x.size() > 0 ? (end + 1) / 2 : start / 2));
  for (std::size_t i = 0; i < x.size(); ++i) y.data[i] = x.data[i] * mask_[i];
}

template <class T>
void Dropout<T>::backward(const Tensor<T>& dy, Tensor<T>* dx) {
  if (!dx) return;
  if (!active_) {
    for (std::size_t i = 0; i < dy.size(); ++i) dx->data[i] += dy.data[i];
    return;
  }
  for (std::size_t i = 0; i < dy.size(); ++i) dx->data[i] += dy.data[i] * mask_[i];
}

template class Conv1d<float>;
template class Conv1d<double>;
template class MaxPool2<float>;
template class MaxPool2<double>;
template class Unpool2<float>;
template class Unpool2<double>;
template class ReLU<float>;
template class ReLU<double>;
template class PReLU<float>;
template class PReLU<double>;
template class Dropout<float>;
template class Dropout<double>;

}  // namespace strider::nn
