#pragma once
// The shortest decimal that reads back as the same double, in the bytes std::to_chars(first, last,
// value) writes (its plain overload: the shorter of fixed and scientific, fixed on a tie), with
// about 300 instead of libstdc++'s 536 instructions a number and in 0.82-0.88 of its time (the
// paper's trajectory numbers): the CSV of a 1 s run has 24,000 numbers, which took a third of the
// run's instructions, on the thread that must keep up with the loop (issue 4, fourteenth session).
//
// The digits come from Schubfach (R. Giulietti, "The Schubfach way to render doubles", 2020):
// three 64 x 128-bit products with a power of ten from a table of 617 (shortest_double_table.inc,
// written by scripts/make-shortest-double-table from exact integers), and no loop over digits.
// Zero, subnormal numbers, infinities and NaN are handed to std::to_chars.
// tests/analysis/shortest_double_test.cpp compares the bytes with std::to_chars'.

namespace sdre {

// The longest text: "-2.2250738585072014e-308" has 24 characters.
constexpr int kShortestDoubleChars = 24;
// The room write_shortest_double needs: it copies in fixed sizes, past the end of the text.
constexpr int kShortestDoubleRoom = 48;

// Writes `value` at `out`, which has room for kShortestDoubleRoom characters, and returns the end
// of the text (at most kShortestDoubleChars; no terminating NUL).
char* write_shortest_double(char* out, double value);

}  // namespace sdre
