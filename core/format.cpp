#include "format.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace pb {

namespace {

#ifdef __cpp_lib_to_chars
std::string shortest_text(double v) {
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, res.ptr);
}
#else
// The same text as std::to_chars(v) for a standard library without it for
// doubles (Emscripten's libc++, the browser build): the fewest significant
// digits that read back to v, written fixed or scientific, whichever is
// shorter (fixed on a tie).
std::string shortest_text(double v) {
    char buf[64];
    int digits = 1;
    for (; digits < 17; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*e", digits - 1, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    std::snprintf(buf, sizeof buf, "%.*e", digits - 1, v);
    const std::string sci = buf;
    const bool negative = sci[0] == '-';
    const std::size_t e = sci.find('e');
    std::string mantissa_digits = sci.substr(negative, e - negative);
    mantissa_digits.erase(std::remove(mantissa_digits.begin(), mantissa_digits.end(), '.'), mantissa_digits.end());
    const int exponent = std::atoi(sci.c_str() + e + 1);
    std::string fixed;
    if (exponent >= digits - 1) {
        // an integer: to_chars writes its exact value, at least exponent + 1 digits
        if (std::size_t(exponent) + 1 > sci.size()) return sci;
        std::snprintf(buf, sizeof buf, "%.0f", v);
        fixed = buf + std::size_t(negative);
    } else if (exponent >= 0) {
        fixed = mantissa_digits.substr(0, std::size_t(exponent) + 1) + "." + mantissa_digits.substr(std::size_t(exponent) + 1);
    } else {
        fixed = "0." + std::string(std::size_t(-exponent - 1), '0') + mantissa_digits;
    }
    if (negative) fixed = "-" + fixed;
    return fixed.size() <= sci.size() ? fixed : sci;
}
#endif

}  // namespace

// Shortest text that reads back to the same double; exponent without "+" or
// leading zeros ("1e-4", not "1e-04").
std::string format_number(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::string s = shortest_text(v);
    const auto e = s.find('e');
    if (e != std::string::npos) {
        std::string mantissa = s.substr(0, e);
        std::string exponent = s.substr(e + 1);
        bool negative = false;
        if (!exponent.empty() && (exponent[0] == '+' || exponent[0] == '-')) {
            negative = exponent[0] == '-';
            exponent.erase(0, 1);
        }
        exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
        s = mantissa + "e" + (negative ? "-" : "") + exponent;
    }
    return s;
}

// A computed quantity in a message: 6 significant digits.
std::string format_rounded(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

// A float literal for TOML/JSON: always has a '.' or an exponent.
std::string format_float(double v) {
    std::string s = format_number(v);
    if (std::isfinite(v) && s.find_first_of(".e") == std::string::npos) s += ".0";
    return s;
}

std::string quoted_string(const std::string& s) {
    std::string out = "\"";
    for (const char c : s) {
        switch (c) {
            case '"': out += "\\\""; break;
            case '\\': out += "\\\\"; break;
            case '\n': out += "\\n"; break;
            case '\t': out += "\\t"; break;
            case '\r': out += "\\r"; break;
            case '\b': out += "\\b"; break;
            case '\f': out += "\\f"; break;
            default:
                if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
                    char buf[8];
                    std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
                    out += buf;
                } else {
                    out += c;
                }
        }
    }
    return out + "\"";
}

std::string format(const char* fmt, ...) {
    va_list args;
    va_start(args, fmt);
    va_list copy;
    va_copy(copy, args);
    const int n = std::vsnprintf(nullptr, 0, fmt, copy);
    va_end(copy);
    std::string out(n > 0 ? n : 0, '\0');
    if (n > 0) std::vsnprintf(out.data(), n + 1, fmt, args);
    va_end(args);
    return out;
}

std::string json_number(double v) {
    if (!std::isfinite(v)) return "null";
    return format("%.17g", v);
}

std::string json_number(std::optional<double> v) { return v ? json_number(*v) : "null"; }

std::string json_string(const std::string& s) { return quoted_string(s); }

std::string count_of(long long n, const std::string& noun) {
    return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

std::string hex_double(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%a", v);
    return buf;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);  // one row of the table, reused
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t above = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diagonal = above;
        }
    }
    return row[b.size()];
}

}  // namespace pb
