// Text and numbers as every writer and message prints them: one place, so a
// scene file, summary.json, a CSV row and an error message agree on how a
// number looks.
#pragma once

#include <optional>
#include <string>

namespace pb {

// Shortest text that reads back to the same double; exponent without "+" or
// leading zeros ("1e-4", not "1e-04"); "nan", "inf", "-inf".
std::string format_number(double v);
// A computed quantity in a message: 6 significant digits.
std::string format_rounded(double v);
// A float literal for TOML/JSON: always has a '.' or an exponent.
std::string format_float(double v);

// A double-quoted string with the escapes TOML and JSON share (\" \\ \n \t
// \r \b \f, other control characters as \u00XX): valid in both.
std::string quoted_string(const std::string& s);

// printf-style formatting into a std::string.
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

// JSON values: numbers with 17 significant digits (exact), NaN, inf or an
// empty optional as null; strings quoted as above.
std::string json_number(double v);
std::string json_number(std::optional<double> v);
std::string json_string(const std::string& s);

// "1 particle", "2 particles": a count with its noun (regular plurals).
std::string count_of(long long n, const std::string& noun);

// Edits (insertions, deletions, substitutions) between two words: how near a
// mistyped name is to a real one, for "did you mean".
std::size_t edit_distance(const std::string& a, const std::string& b);

// Every bit of a double, as C's %a (hexadecimal): for checkpoints.
std::string hex_double(double v);

}  // namespace pb
