#pragma once
// The record of one closed-loop run, one row per sample time t_k = k·T (the state measured at
// t_k, the input computed there and held until t_{k+1}), and how it is written to disk.
#include <Eigen/Core>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

namespace sdre {

// The numbers of a sample besides its vectors.
struct TrajectoryScalars {
  double t = 0.0;
  double lyapunov = 0.0;  // V = xᵀ X(x) x
  double solve_us = 0.0;  // Riccati solve time at this sample [µs] (0 for a fixed gain)
  double residual = 0.0;  // normalised CARE residual of the X used
  int iterations = 0;
  bool fallback = false;  // the gain came from the failure policy, not from this sample's solve
  int slack_tendons = 0;  // tendons with no tension (l ≤ 0, or a curve at zero there)
  int out_of_range_tendons = 0;
  // With the certificate on (NaN where it cannot be formed, e.g. at a fallback gain):
  double vdot = 0.0;  // V̇ = xᵀẊx + 2xᵀXẋ with ẋ from the plant: what really happens
  double xdx = 0.0;   // xᵀΔX(x)x: the model's V̇ (Theorem 2.1)
  double lambda_max = 0.0;  // λ_max(ΔX(x)): < 0 is the theorem's condition (eq. 5)
};

// One sample as a value: what the loop records and hands to RunOptions::check.
struct TrajectorySample : TrajectoryScalars {
  Eigen::VectorXd x;           // [Δq; Δq'] [rad, rad/s]
  Eigen::VectorXd u;           // Δθ [rad]
  Eigen::VectorXd elongation;  // l [m]
  Eigen::VectorXd tension;     // f_t(l) [N]
};

// One stored sample as TrajectorySamples gives it: the same fields, the vectors read in place.
struct TrajectorySampleView : TrajectoryScalars {
  Eigen::Map<const Eigen::VectorXd> x, u, elongation, tension;
};

// The samples of a run in two blocks: the scalars of every sample in one array, and the vectors of
// every sample in the other, sample after sample (x, u, l, tension), rather than four small heap
// blocks per sample (4,000 for a 1 s run, and the first touch of every fresh 4 KiB of heap is a
// page fault: issue 4). One block rather than one per vector also means one heap trim, not four,
// when the trajectory is freed.
// Appended as TrajectorySample values, read as TrajectorySampleView; each vector has the size
// given to reserve() or, without it, the first sample's. A view reads the blocks in place: it is
// valid until the next push_back or reserve.
class TrajectorySamples {
 public:
  class Iterator {
   public:
    using iterator_category = std::input_iterator_tag;
    using value_type = TrajectorySampleView;
    using difference_type = std::ptrdiff_t;
    using pointer = void;
    using reference = TrajectorySampleView;
    Iterator(const TrajectorySamples* samples, std::size_t k) : samples_(samples), k_(k) {}
    TrajectorySampleView operator*() const { return (*samples_)[k_]; }
    Iterator& operator++() {
      ++k_;
      return *this;
    }
    bool operator==(const Iterator& other) const { return k_ == other.k_; }
    bool operator!=(const Iterator& other) const { return k_ != other.k_; }

   private:
    const TrajectorySamples* samples_;
    std::size_t k_;
  };

  // Room for `count` samples with vectors of these sizes: appending them allocates nothing more.
  // Throws std::invalid_argument if samples of other sizes are already stored.
  void reserve(std::size_t count, Eigen::Index states, Eigen::Index inputs, Eigen::Index tendons);
  // Throws std::invalid_argument if a vector's size is not the trajectory's, and std::length_error
  // if the samples are pinned and full.
  void push_back(const TrajectorySample& sample);
  // Pinned, the blocks never move: a push_back that would need more room than reserve() gave
  // throws instead. A TrajectoryCsvStream pins its trajectory while its writer reads the samples
  // already stored (through blocks()) as the run appends more.
  void set_pinned(bool pinned) { pinned_ = pinned; }

  // Reads stored samples through the blocks' addresses, without reading this object again: what
  // a TrajectoryCsvStream's writer uses while the loop appends (push_back writes the vectors'
  // ends, and a reader of this object would share their cache line). Valid while pinned.
  class BlockView {
   public:
    TrajectorySampleView operator[](std::size_t k) const;

   private:
    friend class TrajectorySamples;
    const TrajectoryScalars* scalars_ = nullptr;
    const double* vectors_ = nullptr;
    Eigen::Index states_ = 0, inputs_ = 0, tendons_ = 0;
  };
  BlockView blocks() const;

  std::size_t size() const { return scalars_.size(); }
  bool empty() const { return scalars_.empty(); }
  TrajectorySampleView operator[](std::size_t k) const;
  TrajectorySampleView front() const { return (*this)[0]; }
  TrajectorySampleView back() const { return (*this)[size() - 1]; }
  Iterator begin() const { return {this, 0}; }
  Iterator end() const { return {this, size()}; }

 private:
  void set_sizes(Eigen::Index states, Eigen::Index inputs, Eigen::Index tendons);

  std::vector<TrajectoryScalars> scalars_;
  bool sized_ = false;
  bool pinned_ = false;
  Eigen::Index states_ = 0, inputs_ = 0, tendons_ = 0;
  std::vector<double> vectors_;  // per sample: x, u, l, tension
};

struct Trajectory {
  int joints = 0;
  int tendons = 0;
  bool has_certificate = false;  // the Vdot, xDx, lambda_max columns are filled
  TrajectorySamples samples;
  // Columns t, dq_1..dq_N, dqdot_1..dqdot_N, u_1..u_M, l_1..l_M, tension_1..tension_M, V,
  // solve_us, fallback, residual, iterations (and Vdot, xDx, lambda_max with the certificate);
  // each double as the shortest text that reads back as the same double (write_shortest_double).
  std::string csv() const;
  // Writes csv() to `path` as write_file_atomically() does, formatted and written in blocks of
  // 64 KiB rather than built whole: a 1 s run's CSV is 0.5 MB, and a buffer that size costs its
  // page faults and cache misses on top of the formatting (issue 4).
  void write_csv(const std::string& path) const;
};

// Writes a trajectory's CSV (Trajectory::write_csv, the same bytes) while the run is still adding
// samples to it: a second thread formats the samples published so far, so that the formatting (a
// third of a 1 s bilinear run's instructions, issue 4) overlaps the sample loop instead of
// following it. Where the process may run on one CPU only, nothing is started and finish() writes
// the whole file. The writer removes the previous file at `path` when it starts: until finish(),
// a reader sees that file or none, never part of the new one. Not copyable; one thread publishes
// and finishes.
class TrajectoryCsvStream {
 public:
  // Opens `path`'s temporary file (std::runtime_error naming `path` if it cannot) and pins the
  // trajectory's samples (TrajectorySamples::set_pinned), which must have room for every sample
  // the run will add and must not be touched but by push_back until finish() or destruction.
  TrajectoryCsvStream(Trajectory& trajectory, const std::string& path);
  // Without finish(): stops the writer, removes the temporary file, unpins the samples.
  ~TrajectoryCsvStream();
  TrajectoryCsvStream(const TrajectoryCsvStream&) = delete;
  TrajectoryCsvStream& operator=(const TrajectoryCsvStream&) = delete;

  // The samples [0, count) are stored and final.
  void publish(std::size_t count);
  // Whether a second thread writes: not where the process may run on one CPU only, nor if the
  // thread could not be started.
  bool in_background() const { return in_background_; }
  // Once, when every sample is published: waits for the writer and renames the file into place,
  // as write_file_atomically() does. Rethrows the writer's error (std::runtime_error naming the
  // path); a second call throws std::logic_error.
  void finish();

 private:
  class File;
  void write_published();  // the writer thread
  void stop_writer();

  Trajectory& trajectory_;  // the loop's: the writer reads blocks_ and certificate_ only
  TrajectorySamples::BlockView blocks_;
  bool certificate_ = false;
  std::unique_ptr<File> file_;
  // What the writer writes, on cache lines of its own (the alignas here and on the next member):
  // block_'s length changes with every number the writer formats, and a field of the loop's on
  // the same line missed the cache at nearly every sample. With last_published_ beside block_,
  // publish() cost 0.14 ms of a 1 s run (perf, fourteenth session).
  alignas(64) std::string block_;
  std::size_t written_ = 0;                     // rows formatted so far; the writer's alone
  std::exception_ptr error_;                    // the writer's, read once done_
  alignas(64) std::size_t last_published_ = 0;  // the loop's alone
  bool in_background_ = false;
  // Each on a cache line of its own: the writer polls published_, the loop polls done_.
  alignas(64) std::atomic<std::size_t> published_{0};  // rows it may read; kFinished: no more
  alignas(64) std::atomic<bool> done_{false};          // the writer has written its last block
};

// Writes `text` to `path` through a temporary file in the same directory, renamed to `path`, so a
// reader never sees half a file: it sees the previous file, no file (the previous one is removed
// just before the rename, which ext4 makes much cheaper), or the whole new one. Throws
// std::runtime_error naming the path on failure.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace sdre
