// analysis/shortest_double.hpp against its reference, std::to_chars(first, last, value): the same
// bytes for doubles of every kind (about a million here; 60 million in the session that wrote it),
// and its table against the script that computes it from exact integers.
#include "analysis/shortest_double.hpp"

#include <catch2/catch.hpp>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

namespace {

// The first value whose bytes differ from std::to_chars', as "value: to_chars 'a', ours 'b'", or
// "" if none; also checks the text's length and that nothing past kShortestDoubleRoom is written.
struct Comparison {
  long compared = 0;
  std::string first_difference;
  void operator()(double value) {
    ++compared;
    char expected[64];
    const char* expected_end = std::to_chars(expected, expected + sizeof(expected), value).ptr;
    char ours[sdre::kShortestDoubleRoom + 8];
    std::memset(ours, '#', sizeof(ours));
    const char* ours_end = sdre::write_shortest_double(ours, value);
    const std::string a(expected, static_cast<std::size_t>(expected_end - expected));
    const std::string b(ours, static_cast<std::size_t>(ours_end - ours));
    bool ok = a == b && b.size() <= sdre::kShortestDoubleChars;
    for (std::size_t i = sdre::kShortestDoubleRoom; i < sizeof(ours); ++i) ok &= ours[i] == '#';
    if (!ok && first_difference.empty()) {
      char bits[32];
      std::uint64_t u = 0;
      std::memcpy(&u, &value, sizeof(u));
      std::snprintf(bits, sizeof(bits), "0x%016llx", static_cast<unsigned long long>(u));
      first_difference = std::string(bits) + ": to_chars '" + a + "', ours '" + b + "'";
    }
  }
};

double from_bits(std::uint64_t bits) {
  double value = 0.0;
  std::memcpy(&value, &bits, sizeof(value));
  return value;
}

}  // namespace

TEST_CASE("write_shortest_double writes std::to_chars' bytes for doubles of every kind") {
  std::mt19937_64 random(2015);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Comparison compare;
  constexpr int kEach = 100000;
  for (int i = 0; i < kEach; ++i) {
    compare(from_bits(random()));  // every exponent, subnormals, infinities and NaNs
    compare(unit(random));
    compare(std::ldexp(unit(random), static_cast<int>(random() % 200) - 100));
    // Decimal fractions like a trajectory's times, and integers up to 2^53 and past it.
    compare(static_cast<double>(static_cast<long>(random() % 2000001) - 1000000) / 1000.0);
    compare(static_cast<double>(random() >> 11));
    compare(static_cast<double>(random() >> 8));
    // Dyadic values with 17 significant digits: exact ties between two shortest candidates
    // (559738033843.65625 is as close to ...6562 as to ...6563; the even one wins).
    compare(std::ldexp(static_cast<double>(random() >> 11), -static_cast<int>(random() % 40)));
  }
  // Powers of two (the asymmetric intervals below them) and of ten, with their neighbours.
  for (int e = -1074; e <= 1023; ++e) {
    const double p = std::ldexp(1.0, e);
    for (double v : {p, -p, std::nextafter(p, 0.0), std::nextafter(p, HUGE_VAL)}) compare(v);
  }
  for (int e = -323; e <= 308; ++e) {
    double below = std::pow(10.0, e), above = below;
    for (int j = 0; j < 4; ++j) {
      compare(below);
      compare(above);
      below = std::nextafter(below, 0.0);
      above = std::nextafter(above, HUGE_VAL);
    }
  }
  for (double v : {0.0, -0.0, std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::min(), std::numeric_limits<double>::denorm_min(),
                   std::numeric_limits<double>::epsilon(), 0.1, 0.2, 0.3, 1.0 / 3.0, 2.0 / 3.0,
                   1e21, 1e22, 1e23, 9007199254740992.0, 9007199254740993.0, 123456.0, 1e-4, 1e-5})
    compare(v);
  for (long k = 0; k <= 100000; ++k) compare(static_cast<double>(k) * 0.001);
  INFO(compare.compared << " values; the first difference: " << compare.first_difference);
  CHECK(compare.first_difference.empty());
  CHECK(compare.compared > 800000);
}

TEST_CASE("the shortest-double table is what scripts/make-shortest-double-table computes") {
  const std::string command = std::string(SDRE_SYSTEM_PYTHON) + " " + SDRE_SOURCE_DIR +
                              "/scripts/make-shortest-double-table --check";
  CHECK(std::system(command.c_str()) == 0);
}
