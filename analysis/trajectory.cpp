#include "analysis/trajectory.hpp"

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <utility>

#include "analysis/shortest_double.hpp"

namespace sdre {

namespace {

void append_columns(std::string& out, const char* name, int count) {
  for (int i = 1; i <= count; ++i) out += std::string(",") + name + "_" + std::to_string(i);
}

// Bytes a row takes, about: 24 per number.
std::size_t row_estimate(const Trajectory& t) {
  return 24 * static_cast<std::size_t>(2 * t.joints + 3 * t.tendons + 6);
}

// One sample's row of csv(), its numbers written in place at the end of `out` (grown for the
// longest row, then cut to what was written): the shortest text that reads back as the same
// double, as std::to_chars writes it, with write_shortest_double (analysis/shortest_double.hpp).
void append_row(std::string& out, const TrajectorySampleView& s, bool certificate) {
  const auto numbers = static_cast<std::size_t>(4 + s.x.size() + s.u.size() + s.elongation.size() +
                                                s.tension.size() + (certificate ? 3 : 0));
  const std::size_t start = out.size();
  out.resize(start + numbers * (kShortestDoubleChars + 1) + kShortestDoubleRoom + 16);
  char* p = out.data() + start;
  const auto number = [&p](double value) {
    p = write_shortest_double(p, value);
    *p++ = ',';
  };
  number(s.t);
  for (const Eigen::Map<const Eigen::VectorXd>* v : {&s.x, &s.u, &s.elongation, &s.tension}) {
    for (Eigen::Index i = 0; i < v->size(); ++i) number((*v)[i]);
  }
  number(s.lyapunov);
  number(s.solve_us);
  *p++ = s.fallback ? '1' : '0';
  *p++ = ',';
  number(s.residual);
  p = std::to_chars(p, p + 12, s.iterations).ptr;
  if (certificate) {
    for (double value : {s.vdot, s.xdx, s.lambda_max}) {
      *p++ = ',';
      p = write_shortest_double(p, value);
    }
  }
  *p++ = '\n';
  out.resize(static_cast<std::size_t>(p - out.data()));
}

std::string csv_header(const Trajectory& t) {
  std::string out = "t";
  append_columns(out, "dq", t.joints);
  append_columns(out, "dqdot", t.joints);
  append_columns(out, "u", t.tendons);
  append_columns(out, "l", t.tendons);
  append_columns(out, "tension", t.tendons);
  out += ",V,solve_us,fallback,residual,iterations";
  out += t.has_certificate ? ",Vdot,xDx,lambda_max\n" : "\n";
  return out;
}

// `path`.tmp written in pieces, then renamed to `path`; removed if not committed.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path)
      : path_(std::move(path)),
        temporary_(path_ + ".tmp"),
        file_(std::fopen(temporary_.c_str(), "wb")) {
    if (file_ == nullptr) {
      throw std::runtime_error(path_ + ": cannot be written (" + std::strerror(errno) + ")");
    }
    // Every write is a whole block already; and without a buffer of its own, a write from
    // TrajectoryCsvStream's thread allocates nothing (its first malloc would make the thread
    // an arena of its own: 64 MiB of address space and its first page faults).
    std::setvbuf(file_, nullptr, _IONBF, 0);
  }
  ~AtomicFile() {
    if (file_ == nullptr) return;
    std::fclose(file_);
    std::remove(temporary_.c_str());
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(const std::string& text) {
    if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) {
      throw std::runtime_error(path_ + ": write failed (disk full?)");
    }
  }
  // Removes the previous file at `path` now rather than in commit() (a reader then sees no file
  // until the commit). TrajectoryCsvStream's writer does it, off the loop's thread.
  void remove_previous() {
    ::unlink(path_.c_str());  // a file only; a missing one is fine
    previous_removed_ = true;
  }
  void commit() {
    const bool ok = std::fflush(file_) == 0 && std::ferror(file_) == 0;
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!ok || !closed) {
      std::remove(temporary_.c_str());
      throw std::runtime_error(path_ + ": write failed (disk full?)");
    }
    // The previous file goes first: renaming over it makes ext4 allocate and start writing the
    // new one at once (auto_da_alloc), 0.3 ms for a 0.5 MB CSV here, against 0.03 ms without.
    if (!previous_removed_) ::unlink(path_.c_str());
    std::error_code ec;
    std::filesystem::rename(temporary_, path_, ec);
    if (ec) {
      std::remove(temporary_.c_str());  // nothing left behind but what was there
      throw std::runtime_error(path_ + ": cannot be written (" + ec.message() + ")");
    }
  }

 private:
  std::string path_;
  std::string temporary_;
  std::FILE* file_;
  bool previous_removed_ = false;
};

constexpr std::size_t kCsvBlock = 64 * 1024;

// A block of CSV text with room for kCsvBlock and more than a row of the longest numbers, so that
// appending rows until it is full never allocates (the writer thread's must not).
std::string csv_block(const Trajectory& t) {
  std::string block = csv_header(t);
  block.reserve(kCsvBlock + 4 * row_estimate(t));
  return block;
}

// Appends the rows [from, to) to `block`, writing it to `file` each time it reaches kCsvBlock.
void write_rows(AtomicFile& file, std::string& block, const TrajectorySamples::BlockView& samples,
                std::size_t from, std::size_t to, bool certificate) {
  for (std::size_t k = from; k < to; ++k) {
    append_row(block, samples[k], certificate);
    if (block.size() >= kCsvBlock) {
      file.write(block);
      block.clear();
    }
  }
}

void append(std::vector<double>& block, const Eigen::VectorXd& v) {
  block.insert(block.end(), v.data(), v.data() + v.size());
}

}  // namespace

void TrajectorySamples::set_sizes(Eigen::Index states, Eigen::Index inputs, Eigen::Index tendons) {
  if (sized_ && (states != states_ || inputs != inputs_ || tendons != tendons_)) {
    const auto sizes = [](Eigen::Index x, Eigen::Index u, Eigen::Index l) {
      return "x " + std::to_string(x) + ", u " + std::to_string(u) + ", l and tension " +
             std::to_string(l);
    };
    throw std::invalid_argument("trajectory: a sample of sizes " + sizes(states, inputs, tendons) +
                                " in a trajectory of " + sizes(states_, inputs_, tendons_));
  }
  sized_ = true;
  states_ = states;
  inputs_ = inputs;
  tendons_ = tendons;
}

void TrajectorySamples::reserve(std::size_t count, Eigen::Index states, Eigen::Index inputs,
                                Eigen::Index tendons) {
  set_sizes(states, inputs, tendons);
  scalars_.reserve(count);
  vectors_.reserve(count * static_cast<std::size_t>(states + inputs + 2 * tendons));
}

void TrajectorySamples::push_back(const TrajectorySample& sample) {
  if (pinned_ && (scalars_.size() == scalars_.capacity() ||
                  vectors_.capacity() - vectors_.size() <
                      static_cast<std::size_t>(states_ + inputs_ + 2 * tendons_))) {
    throw std::length_error(
        "trajectory: more samples than reserved while its CSV is being written");
  }
  if (sample.tension.size() != sample.elongation.size()) {
    throw std::invalid_argument("trajectory: a sample with " +
                                std::to_string(sample.elongation.size()) + " elongations and " +
                                std::to_string(sample.tension.size()) + " tensions");
  }
  set_sizes(sample.x.size(), sample.u.size(), sample.elongation.size());
  scalars_.push_back(static_cast<const TrajectoryScalars&>(sample));
  append(vectors_, sample.x);
  append(vectors_, sample.u);
  append(vectors_, sample.elongation);
  append(vectors_, sample.tension);
}

TrajectorySamples::BlockView TrajectorySamples::blocks() const {
  BlockView view;
  view.scalars_ = scalars_.data();
  view.vectors_ = vectors_.data();
  view.states_ = states_;
  view.inputs_ = inputs_;
  view.tendons_ = tendons_;
  return view;
}

TrajectorySampleView TrajectorySamples::BlockView::operator[](std::size_t k) const {
  const double* x = vectors_ + k * static_cast<std::size_t>(states_ + inputs_ + 2 * tendons_);
  const double* u = x + states_;
  const double* elongation = u + inputs_;
  const double* tension = elongation + tendons_;
  using Map = Eigen::Map<const Eigen::VectorXd>;
  return {scalars_[k], Map(x, states_), Map(u, inputs_), Map(elongation, tendons_),
          Map(tension, tendons_)};
}

TrajectorySampleView TrajectorySamples::operator[](std::size_t k) const { return blocks()[k]; }

std::string Trajectory::csv() const {
  std::string out = csv_header(*this);
  out.reserve(out.size() + samples.size() * row_estimate(*this));
  for (const TrajectorySampleView& s : samples) append_row(out, s, has_certificate);
  return out;
}

void Trajectory::write_csv(const std::string& path) const {
  AtomicFile file(path);
  std::string block = csv_block(*this);
  write_rows(file, block, samples.blocks(), 0, samples.size(), has_certificate);
  file.write(block);
  file.commit();
}

namespace {

constexpr std::size_t kFinished = std::size_t{1} << (8 * sizeof(std::size_t) - 1);
// The loop publishes once every this many samples. The writer polls published_, so every store
// takes its cache line back from the other CPU; and lagging a few samples behind, the writer does
// not read the lines the loop is writing.
constexpr std::size_t kSamplesPerPublish = 16;
// How long either thread spins for the other before it sleeps. Sleeping is cheap, but here a CPU
// woken from sleep ran again only after 0.2-0.3 ms (benchmarks/README.md, tenth session): about
// what a spin costs the other, idle CPU, and much more than the waits a run has.
constexpr auto kSpinFor = std::chrono::microseconds(500);

// Spins until `ready()` or kSpinFor has passed; says which.
template <class Ready>
bool spin_until(Ready ready) {
  const auto until = std::chrono::steady_clock::now() + kSpinFor;
  for (;;) {
    for (int i = 0; i < 64; ++i) {
      if (ready()) return true;
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();  // lets the other hardware thread of a core run meanwhile
#endif
    }
    if (std::chrono::steady_clock::now() > until) return ready();
  }
}

// A CPU this process may run on other than the one it is on, or -1.
int other_cpu() {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof(allowed), &allowed) != 0) return -1;
  const int current = sched_getcpu();
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (cpu != current && CPU_ISSET(cpu, &allowed)) return cpu;
  }
  return -1;
}

}  // namespace

class TrajectoryCsvStream::File : public AtomicFile {
 public:
  using AtomicFile::AtomicFile;
};

TrajectoryCsvStream::TrajectoryCsvStream(Trajectory& trajectory, const std::string& path)
    : trajectory_(trajectory),
      blocks_(trajectory.samples.blocks()),
      certificate_(trajectory.has_certificate),
      file_(std::make_unique<File>(path)),
      block_(csv_block(trajectory)) {
  trajectory_.samples.set_pinned(true);
  const int cpu = other_cpu();
  if (cpu < 0) return;  // one CPU: finish() writes it all
  // The writer starts on the other CPU: left to the scheduler, a new thread here waited behind
  // the loop's for up to a scheduler tick (4 ms; benchmarks/README.md, tenth session). Once
  // running it may move anywhere the process may. It is detached: finish() waits for done_, its
  // last touch of this object, and not for the thread's exit (a join that sleeps is 0.2-0.3 ms).
  cpu_set_t place;
  CPU_ZERO(&place);
  CPU_SET(cpu, &place);
  pthread_attr_t attributes;
  if (pthread_attr_init(&attributes) != 0) return;
  pthread_attr_setaffinity_np(&attributes, sizeof(place), &place);
  pthread_attr_setdetachstate(&attributes, PTHREAD_CREATE_DETACHED);
  const auto body = [](void* stream) -> void* {
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    if (sched_getaffinity(getpid(), sizeof(allowed), &allowed) == 0)
      sched_setaffinity(0, sizeof(allowed), &allowed);
    auto* self = static_cast<TrajectoryCsvStream*>(stream);
    self->file_->remove_previous();  // 0.1-0.2 ms for a 0.5 MB file, here rather than in the loop
    self->write_published();
    return nullptr;
  };
  pthread_t thread{};
  in_background_ = pthread_create(&thread, &attributes, body, this) == 0;
  pthread_attr_destroy(&attributes);
}

TrajectoryCsvStream::~TrajectoryCsvStream() {
  stop_writer();
  trajectory_.samples.set_pinned(false);
}

void TrajectoryCsvStream::publish(std::size_t count) {
  if (count - last_published_ < kSamplesPerPublish) return;
  last_published_ = count;
  published_.store(count, std::memory_order_release);
  published_.notify_one();  // a load, but for a writer that went to sleep
}

void TrajectoryCsvStream::write_published() {
  try {
    for (;;) {
      const std::size_t published = published_.load(std::memory_order_acquire);
      const std::size_t count = published & ~kFinished;
      write_rows(*file_, block_, blocks_, written_, count, certificate_);
      written_ = count;
      if ((published & kFinished) != 0) break;
      const auto changed = [&] { return published_.load(std::memory_order_acquire) != published; };
      if (!spin_until(changed)) published_.wait(published, std::memory_order_acquire);
    }
    file_->write(block_);
  } catch (...) {
    error_ = std::current_exception();
  }
  done_.store(true, std::memory_order_release);  // the last touch of *this
}

void TrajectoryCsvStream::stop_writer() {
  // Once done_ is set the writer reads nothing more: a second call (the destructor's after
  // finish()) has nothing to stop.
  if (!in_background_ || done_.load(std::memory_order_acquire)) return;
  published_.store(trajectory_.samples.size() | kFinished, std::memory_order_release);
  published_.notify_one();
  const auto done = [&] { return done_.load(std::memory_order_acquire); };
  while (!spin_until(done)) std::this_thread::sleep_for(std::chrono::microseconds(100));
}

void TrajectoryCsvStream::finish() {
  if (!file_) throw std::logic_error("TrajectoryCsvStream::finish() called twice");
  if (in_background_) {
    stop_writer();
  } else {
    published_.store(trajectory_.samples.size() | kFinished);
    write_published();
  }
  trajectory_.samples.set_pinned(false);
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  std::exchange(file_, nullptr)->commit();
}

void write_file_atomically(const std::string& path, const std::string& text) {
  AtomicFile file(path);
  file.write(text);
  file.commit();
}

}  // namespace sdre
