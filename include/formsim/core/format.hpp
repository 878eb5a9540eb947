#pragma once
/// @file
/// Numbers as text, for messages and files that must read back bit for bit.

#include <string>

namespace formsim {

/// The shortest decimal text that parses back to exactly @p value ("0.1", "400", "1e-05");
/// "nan", "inf", "-inf" for the non-finite values.
std::string FormatNumber(double value);

/// Room WriteShortest() needs at @p out: its longest text is 24 characters
/// ("-2.2250738585072014e-308"), and it may scribble a few bytes past the text's end.
inline constexpr int kShortestMaxChars = 48;

/// Writes exactly the characters of std::to_chars(out, out + 32, value) (the
/// shortest round-trip text, fixed or scientific, whichever is shorter; fixed on a tie) and
/// returns the end. Zero and 2^-73 <= |value| < 2^53 (1.06e-22 .. 9.0e15) are converted here
/// with exact integer arithmetic, about 1.7 times as fast as the standard library's for the
/// numbers a run logs (docs/performance.md); all others go to std::to_chars. @p out must have
/// room for kShortestMaxChars.
char* WriteShortest(char* out, double value);

}  // namespace formsim
