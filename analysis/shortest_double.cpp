#include "analysis/shortest_double.hpp"

#include <charconv>
#include <cstdint>
#include <cstring>

namespace sdre {

namespace {

// g(k) = ceil(10^-k 2^(125 - floor(-k log2 10))), 2^125 <= g < 2^126, as g = high 2^63 + low.
struct Power {
  std::uint64_t high, low;
};
constexpr int kMinExponent = -324;  // the k of the table's first row
constexpr Power kPowers[] = {
#include "analysis/shortest_double_table.inc"
};

// floor(q log10 2), floor(q log10 2 - log10(4/3)) and floor(k log2 10), exact over the exponents
// of doubles (scripts/make-shortest-double-table checks them).
int floor_log10_pow2(int q) { return static_cast<int>((std::int64_t{q} * 661971961083) >> 41); }
int floor_log10_three_quarters_pow2(int q) {
  return static_cast<int>((std::int64_t{q} * 661971961083 - 274743187321) >> 41);
}
int floor_log2_pow10(int k) { return static_cast<int>((std::int64_t{k} * 913124641741) >> 38); }

// floor(g cp / 2^127), rounded to odd: its last bit set if the division left a remainder.
std::uint64_t round_to_odd(const Power& g, std::uint64_t cp) {
  __extension__ using U128 = unsigned __int128;  // GCC and Clang on 64-bit targets
  const U128 low = static_cast<U128>(g.low) * cp;
  const U128 sum = static_cast<U128>(g.high) * cp + (low >> 63);  // g cp / 2^63, floored
  // What the floors cut off: sum's low 64 bits, and low's 63 bits below the ones added to sum.
  const auto remainder = static_cast<std::uint64_t>(sum) | (static_cast<std::uint64_t>(low) << 1);
  return static_cast<std::uint64_t>(sum >> 64) | static_cast<std::uint64_t>(remainder != 0);
}

constexpr char kTwoDigits[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

[[gnu::always_inline]] inline void write_2_digits(char* p, std::uint64_t d) {
  std::memcpy(p, kTwoDigits + 2 * d, 2);
}

// d < 10^8 as 8 digits, zero-padded: the pairs are independent, not a chain of divisions.
[[gnu::always_inline]] inline void write_8_digits(char* p, std::uint64_t d) {
  const std::uint64_t high = d / 10000, low = d % 10000;
  write_2_digits(p, high / 100);
  write_2_digits(p + 2, high % 100);
  write_2_digits(p + 4, low / 100);
  write_2_digits(p + 6, low % 100);
}

// d < 10^18 as 18 digits, zero-padded.
void write_18_digits(char* p, std::uint64_t d) {
  constexpr std::uint64_t k1e8 = 100000000, k1e16 = k1e8 * k1e8;
  const std::uint64_t rest = d % k1e16;
  write_2_digits(p, d / k1e16);
  write_8_digits(p + 2, rest / k1e8);
  write_8_digits(p + 10, rest % k1e8);
}

// 8 characters of a digit string as a little-endian word, '0' bytes made zero bytes.
std::uint64_t zeros_to_nul(const char* p) {
  std::uint64_t w = 0;
  std::memcpy(&w, p, sizeof(w));
  return w ^ 0x3030303030303030;
}

// value = digits 10^exponent (0 < digits < 10^18), as std::to_chars writes it, the trailing zeros
// of digits dropped. The zeros are counted in the written digits, by bit scans, where dividing
// them out would be a chain of divisions. The copies have fixed sizes (a few moves, not a call to
// memcpy), so they may write past the end of the text, within kShortestDoubleRoom, and read past
// the digits, within `buffer`.
char* write_decimal(char* out, std::uint64_t digits, int exponent) {
  constexpr int kDigits = 18;
  char buffer[24 + kDigits] = {};
  std::memset(buffer, '0', 6);
  write_18_digits(buffer + 6, digits);  // buffer[0, 24): the digits zero-padded to 24
  const std::uint64_t w0 = zeros_to_nul(buffer), w1 = zeros_to_nul(buffer + 8);
  const std::uint64_t w2 = zeros_to_nul(buffer + 16);
  // '0's from the front (the words' low bytes) and from the back (their high bytes); digits > 0.
  const int leading = w0 != 0   ? __builtin_ctzll(w0) / 8
                      : w1 != 0 ? 8 + __builtin_ctzll(w1) / 8
                                : 16 + __builtin_ctzll(w2) / 8;
  const int trailing = w2 != 0   ? __builtin_clzll(w2) / 8
                       : w1 != 0 ? 8 + __builtin_clzll(w1) / 8
                                 : 16 + __builtin_clzll(w0) / 8;
  const int n = 24 - leading - trailing;
  const char* d = buffer + leading;           // the significant digits
  const int x = exponent + trailing + n - 1;  // value = d.ddd 10^x
  const int x_size = (x <= -100 || x >= 100) ? 3 : 2;
  const int scientific_length = n + (n > 1 ? 1 : 0) + 2 + x_size;
  const int fixed_length = x >= 0 ? (n <= x + 1 ? x + 1 : n + 1) : n + 1 - x;
  // Fixed when it is not longer; then -4 <= x <= n + 4, and fewer than 8 zeros are written.
  if (fixed_length <= scientific_length) {
    if (x < 0) {  // 0.000ddd
      std::memset(out, '0', 8);
      out[1] = '.';
      std::memcpy(out + 1 - x, d, kDigits);
      return out + 1 - x + n;
    }
    std::memcpy(out, d, kDigits);
    if (n <= x + 1) {  // ddd000
      std::memset(out + n, '0', 8);
      return out + x + 1;
    }
    out[x + 1] = '.';  // dd.ddd
    std::memcpy(out + x + 2, d + x + 1, kDigits);
    return out + n + 1;
  }
  out[0] = d[0];  // d.ddde+xx
  out[1] = '.';
  std::memcpy(out + 2, d + 1, kDigits - 1);
  out += n > 1 ? n + 1 : 1;
  *out++ = 'e';
  *out++ = x < 0 ? '-' : '+';
  const int magnitude = x < 0 ? -x : x;
  if (magnitude >= 100) {
    *out++ = static_cast<char>('0' + magnitude / 100);
    write_2_digits(out, static_cast<std::uint64_t>(magnitude % 100));
  } else {
    write_2_digits(out, static_cast<std::uint64_t>(magnitude));
  }
  return out + 2;
}

}  // namespace

char* write_shortest_double(char* out, double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof(bits));
  const std::uint64_t fraction = bits & ((std::uint64_t{1} << 52) - 1);
  const auto biased = static_cast<int>((bits >> 52) & 0x7ff);
  // Zero, subnormal, infinite and NaN; and 2^53 and above, which to_chars writes in fixed notation
  // (up to 10^21) with all the digits of their exact value, not the shortest ones.
  if (biased == 0 || biased >= 1075 + 1) {
    return std::to_chars(out, out + kShortestDoubleRoom, value).ptr;
  }
  if ((bits >> 63) != 0) *out++ = '-';
  // value = c 2^q; its rounding interval is (c -+ 1/2) 2^q (c - 1/4 below a power of two, where
  // the next double down is closer), ends included when c is even. In quarters: cbl, cb, cbr.
  const int q = biased - 1075;
  const std::uint64_t c = (std::uint64_t{1} << 52) | fraction;
  const std::uint64_t cb = c << 2, cbr = cb + 2;
  std::uint64_t cbl = 0;
  int k = 0;
  if (fraction != 0 || biased == 1) {
    cbl = cb - 2;
    k = floor_log10_pow2(q);
  } else {
    cbl = cb - 1;
    k = floor_log10_three_quarters_pow2(q);
  }
  // The interval scaled by 10^-k, in quarters and rounded to odd: s = floor(value 10^-k) has
  // 16 or 17 digits, and the interval is narrower than 10 units of s.
  const int h = q + floor_log2_pow10(-k) + 2;
  const Power& g = kPowers[k - kMinExponent];
  const std::uint64_t vb = round_to_odd(g, cb << h);
  const std::uint64_t vbl = round_to_odd(g, cbl << h);
  const std::uint64_t vbr = round_to_odd(g, cbr << h);
  const std::uint64_t open = c & 1;  // an odd c: the interval's ends are not in it
  const std::uint64_t s = vb >> 2;
  std::uint64_t digits = 0;
  // One digit fewer: the interval holds at most one multiple of 10, sp10 or tp10.
  const std::uint64_t sp10 = 10 * (s / 10), tp10 = sp10 + 10;
  const bool sp10_in = vbl + open <= sp10 << 2;
  const bool tp10_in = (tp10 << 2) + open <= vbr;
  if (sp10_in != tp10_in) {
    digits = sp10_in ? sp10 : tp10;
  } else {
    // All digits: s or s + 1, whichever is in; if both are, the closer one, or the even one.
    const std::uint64_t t = s + 1;
    const bool s_in = vbl + open <= s << 2;
    const bool t_in = (t << 2) + open <= vbr;
    if (s_in != t_in) {
      digits = s_in ? s : t;
    } else {
      const auto above = static_cast<std::int64_t>(vb - ((s + t) << 1));  // 4 (v - s - 1/2)
      digits = (above < 0 || (above == 0 && (s & 1) == 0)) ? s : t;
    }
  }
  return write_decimal(out, digits, k);
}

}  // namespace sdre
