// analysis/trajectory: Trajectory::write_csv() and TrajectoryCsvStream write the bytes of csv(),
// atomically.
#include "analysis/trajectory.hpp"

#include <sched.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "tests/support/temp_files.hpp"

namespace {

// Awkward numbers: negative zero, subnormals, NaN and infinities, large and tiny.
sdre::TrajectorySample sample(int k, bool certificate) {
  sdre::TrajectorySample s;
  const double v = std::sin(0.7 * k) * std::pow(10.0, (k % 41) - 20);
  s.t = 0.001 * k;
  s.x = Eigen::Vector4d(v, -v, k % 7 == 0 ? -0.0 : 1.0 / (k + 3), 4.9e-324 * (k % 3));
  s.u = Eigen::VectorXd::Constant(6, v * 1e-3);
  s.elongation = Eigen::VectorXd::LinSpaced(6, -v, v);
  s.tension = Eigen::VectorXd::Constant(
      6, k % 11 == 0 ? std::numeric_limits<double>::infinity() : 600.0 + v);
  s.lyapunov = std::exp(-0.01 * k);
  s.solve_us = 2.5 + k;
  s.residual = k % 13 == 0 ? std::numeric_limits<double>::quiet_NaN() : 1e-17 * k;
  s.iterations = k % 9;
  s.fallback = k % 17 == 0;
  if (certificate) s.vdot = s.xdx = s.lambda_max = -v;
  return s;
}

}  // namespace

TEST_CASE("trajectory: write_csv writes csv() byte for byte, in blocks", "[csv]") {
  const sdre::test::TempDir dir;
  for (const bool certificate : {false, true}) {
    // 0 rows, one row, and enough rows for several 64 KiB blocks.
    for (const int samples : {0, 1, 3000}) {
      sdre::Trajectory t;
      t.joints = 2;
      t.tendons = 6;
      t.has_certificate = certificate;
      for (int k = 0; k < samples; ++k) t.samples.push_back(sample(k, certificate));
      const std::string path = dir.path("t.csv");
      t.write_csv(path);
      INFO("certificate " << certificate << ", " << samples << " samples");
      CHECK(sdre::test::read_file(path) == t.csv());
      CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
    }
  }
}

namespace {
// Keeps the calling thread on the CPU it is on while in scope: a TrajectoryCsvStream made then sees
// one CPU and writes everything in finish(), without a second thread.
// The CPUs the calling thread may run on.
int allowed_cpus() {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  return sched_getaffinity(0, sizeof(allowed), &allowed) == 0 ? CPU_COUNT(&allowed) : 1;
}

class OnOneCpu {
 public:
  OnOneCpu() {
    sched_getaffinity(0, sizeof(saved_), &saved_);
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(sched_getcpu(), &one);
    sched_setaffinity(0, sizeof(one), &one);
  }
  ~OnOneCpu() { sched_setaffinity(0, sizeof(saved_), &saved_); }
  OnOneCpu(const OnOneCpu&) = delete;
  OnOneCpu& operator=(const OnOneCpu&) = delete;

 private:
  cpu_set_t saved_{};
};
}  // namespace

TEST_CASE("trajectory: a CSV stream writes csv() byte for byte as the samples come", "[csv]") {
  const sdre::test::TempDir dir;
  for (const bool one_cpu : {false, true}) {
    for (const bool certificate : {false, true}) {
      for (const int samples : {0, 1, 3000}) {
        INFO((one_cpu ? "one CPU, " : "")
             << "certificate " << certificate << ", " << samples << " samples");
        std::unique_ptr<OnOneCpu> pinned_thread;
        if (one_cpu) pinned_thread = std::make_unique<OnOneCpu>();
        sdre::Trajectory t;
        t.joints = 2;
        t.tendons = 6;
        t.has_certificate = certificate;
        t.samples.reserve(static_cast<std::size_t>(samples), 4, 6, 6);
        // From the second stream on, the last one's file is there to be replaced.
        const std::string path = dir.path("t.csv");
        const std::string previous =
            std::filesystem::exists(path) ? sdre::test::read_file(path) : "";
        sdre::TrajectoryCsvStream stream(t, path);
        CHECK(stream.in_background() == (allowed_cpus() > 1));
        for (int k = 0; k < samples; ++k) {
          t.samples.push_back(sample(k, certificate));
          stream.publish(t.samples.size());
        }
        // Until it is whole, the previous file or none (the writer may have removed it; a file
        // opened before that still reads whole).
        if (std::ifstream before(path, std::ios::binary); before) {
          CHECK(std::string(std::istreambuf_iterator<char>(before), {}) == previous);
        }
        stream.finish();
        CHECK(sdre::test::read_file(path) == t.csv());
        CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
        CHECK_THROWS_AS(stream.finish(), std::logic_error);
      }
    }
  }
}

TEST_CASE("trajectory: a CSV stream pins the samples, and leaves no file unless finished",
          "[csv][errors]") {
  const sdre::test::TempDir dir;
  const std::string path = dir.path("t.csv");
  sdre::Trajectory t;
  t.samples.reserve(2, 4, 6, 6);
  {
    sdre::TrajectoryCsvStream stream(t, path);
    t.samples.push_back(sample(1, false));
    t.samples.push_back(sample(2, false));
    stream.publish(2);
    // A third sample would move the blocks the writer reads.
    CHECK_THROWS_WITH(t.samples.push_back(sample(3, false)),
                      Catch::Contains("more samples than reserved while its CSV is being written"));
    CHECK(t.samples.size() == 2);
  }  // not finished: as if the run had thrown
  CHECK_FALSE(std::filesystem::exists(path));
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
  t.samples.push_back(sample(3, false));  // unpinned again
  CHECK(t.samples.size() == 3);

  const std::string missing = dir.path("missing/t.csv");
  CHECK_THROWS_WITH(sdre::TrajectoryCsvStream(t, missing),
                    Catch::Contains(missing + ": cannot be written (No such file"));
  t.samples.push_back(sample(4, false));  // a stream that failed to open pins nothing
}

TEST_CASE("trajectory: write_csv into a folder that does not exist names the path",
          "[csv][errors]") {
  const sdre::test::TempDir dir;
  sdre::Trajectory t;
  t.samples.push_back(sample(1, false));
  const std::string path = dir.path("missing/t.csv");
  CHECK_THROWS_WITH(t.write_csv(path), Catch::Contains(path + ": cannot be written (No such file"));
}

TEST_CASE("trajectory: the samples read back as pushed, and their sizes are checked",
          "[trajectory]") {
  sdre::Trajectory t;
  t.samples.reserve(2, 4, 6, 6);
  const sdre::TrajectorySample first = sample(3, true), second = sample(4, true);
  t.samples.push_back(first);
  t.samples.push_back(second);
  REQUIRE(t.samples.size() == 2);
  std::size_t k = 0;
  for (const sdre::TrajectorySampleView& s : t.samples) {
    const sdre::TrajectorySample& pushed = k++ == 0 ? first : second;
    CHECK(s.t == pushed.t);
    CHECK(s.iterations == pushed.iterations);
    CHECK(s.xdx == pushed.xdx);
    CHECK(s.x == pushed.x);
    CHECK(s.u == pushed.u);
    CHECK(s.elongation == pushed.elongation);
    CHECK(s.tension == pushed.tension);
  }
  CHECK(k == 2);
  CHECK(t.samples.back().t == second.t);

  sdre::TrajectorySample other = sample(5, false);
  other.u = Eigen::VectorXd::Zero(5);
  CHECK_THROWS_WITH(t.samples.push_back(other),
                    Catch::Contains("a sample of sizes x 4, u 5, l and tension 6") &&
                        Catch::Contains("in a trajectory of x 4, u 6, l and tension 6"));
  other = sample(5, false);
  other.tension = Eigen::VectorXd::Zero(2);
  CHECK_THROWS_WITH(t.samples.push_back(other), Catch::Contains("6 elongations and 2 tensions"));
  CHECK_THROWS_AS(t.samples.reserve(10, 2, 2, 2), std::invalid_argument);
  CHECK(t.samples.size() == 2);
}
