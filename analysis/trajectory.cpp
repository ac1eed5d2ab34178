#include "analysis/trajectory.hpp"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

namespace sdre {

namespace {
void append_double(std::string& out, double value) {
  char buffer[32];
  // Shortest representation that round-trips.
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

void append_columns(std::string& out, const char* name, int count) {
  for (int i = 1; i <= count; ++i) out += std::string(",") + name + "_" + std::to_string(i);
}

// Bytes a row takes, about: 24 per number.
std::size_t row_estimate(const Trajectory& t) {
  return 24 * static_cast<std::size_t>(2 * t.joints + 3 * t.tendons + 6);
}

// One sample's row of csv().
void append_row(std::string& out, const TrajectorySampleView& s, bool certificate) {
  append_double(out, s.t);
  for (const Eigen::Map<const Eigen::VectorXd>* v : {&s.x, &s.u, &s.elongation, &s.tension}) {
    for (Eigen::Index i = 0; i < v->size(); ++i) {
      out += ',';
      append_double(out, (*v)[i]);
    }
  }
  for (double value : {s.lyapunov, s.solve_us}) {
    out += ',';
    append_double(out, value);
  }
  out += s.fallback ? ",1," : ",0,";
  append_double(out, s.residual);
  out += ',';
  out += std::to_string(s.iterations);
  if (certificate) {
    for (double value : {s.vdot, s.xdx, s.lambda_max}) {
      out += ',';
      append_double(out, value);
    }
  }
  out += '\n';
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
    ::unlink(path_.c_str());  // a file only; a missing one is fine
    std::error_code ec;
    std::filesystem::rename(temporary_, path_, ec);
    if (ec) throw std::runtime_error(path_ + ": cannot be written (" + ec.message() + ")");
  }

 private:
  std::string path_;
  std::string temporary_;
  std::FILE* file_;
};

constexpr std::size_t kCsvBlock = 64 * 1024;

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

TrajectorySampleView TrajectorySamples::operator[](std::size_t k) const {
  const double* x =
      vectors_.data() + k * static_cast<std::size_t>(states_ + inputs_ + 2 * tendons_);
  const double* u = x + states_;
  const double* elongation = u + inputs_;
  const double* tension = elongation + tendons_;
  using Map = Eigen::Map<const Eigen::VectorXd>;
  return {scalars_[k], Map(x, states_), Map(u, inputs_), Map(elongation, tendons_),
          Map(tension, tendons_)};
}

std::string Trajectory::csv() const {
  std::string out = csv_header(*this);
  out.reserve(out.size() + samples.size() * row_estimate(*this));
  for (const TrajectorySampleView& s : samples) append_row(out, s, has_certificate);
  return out;
}

void Trajectory::write_csv(const std::string& path) const {
  AtomicFile file(path);
  std::string block = csv_header(*this);
  block.reserve(kCsvBlock + 2 * row_estimate(*this));
  for (const TrajectorySampleView& s : samples) {
    append_row(block, s, has_certificate);
    if (block.size() >= kCsvBlock) {
      file.write(block);
      block.clear();
    }
  }
  file.write(block);
  file.commit();
}

void write_file_atomically(const std::string& path, const std::string& text) {
  AtomicFile file(path);
  file.write(text);
  file.commit();
}

}  // namespace sdre
