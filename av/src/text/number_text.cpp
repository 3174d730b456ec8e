// fmt's shortest text ("{}") has the digits std::to_chars has but its own layout: fixed
// notation from 1e-4 up to 1e16 whatever the length, and a whole number's digits padded with
// zeros. So the shortest digits are taken from fmt's Dragonbox itself
// (fmt::detail::dragonbox::to_decimal, exported by libfmt; format_to's layer around it costs
// more than the digits) and laid out here as std::to_chars lays them out.
#include "text/number_text.hpp"

#include "text/plain_decimal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <fast_float/fast_float.h>
#include <fmt/compile.h>
#include <fmt/format.h>

namespace av {
namespace text {

namespace {

// Characters of a number with n significant digits, the first of them at 10^first, in each
// notation (no sign).
int fixed_chars(int n, int first) {
    if (first >= n - 1) return first + 1;
    return first >= 0 ? n + 1 : n + 1 - first;
}
int exponent_chars(int n, int first) {
    const int magnitude = first < 0 ? -first : first;
    return n + (n > 1 ? 1 : 0) + 2 + (magnitude >= 100 ? 3 : 2);
}

// The n digits at `digits` as d.ddde±XX at `out`; returns the end.
char* write_exponent_form(char* out, const char* digits, int n, int first) {
    *out++ = digits[0];
    if (n > 1) {
        *out++ = '.';
        out = std::copy(digits + 1, digits + n, out);
    }
    *out++ = 'e';
    *out++ = first < 0 ? '-' : '+';
    return fmt::format_to(out, FMT_COMPILE("{:02}"), first < 0 ? -first : first);
}

// A whole number in fixed notation: every digit of the value, as printf("%.0f") writes it.
template <class T>
char* write_whole(char* out, T v) {
    return fmt::format_to(out, FMT_COMPILE("{:.0f}"), v);
}

// The shortest digits laid out as std::to_chars lays them out.
template <class T>
char* write_shortest_text(char* out, T v) {
    if (std::signbit(v)) *out++ = '-';
    if (v == 0) {
        *out = '0';
        return out + 1;
    }
    auto decimal = fmt::detail::dragonbox::to_decimal(std::fabs(v));
    const fmt::format_int text(decimal.significand);
    const char* const digits = text.data();
    const int n = static_cast<int>(text.size()), first = decimal.exponent + n - 1;
    if (fixed_chars(n, first) > exponent_chars(n, first)) return write_exponent_form(out, digits, n, first);
    if (decimal.exponent >= 0) {
        // Beyond 2^digits the padded digits may not be the value's own.
        constexpr T kExact = static_cast<T>(std::uint64_t{1} << std::numeric_limits<T>::digits);
        if (std::fabs(v) >= kExact) return write_whole(out, std::fabs(v));
        return std::fill_n(std::copy(digits, digits + n, out), decimal.exponent, '0');
    }
    if (first >= 0) {
        out = std::copy(digits, digits + first + 1, out);
        *out++ = '.';
        return std::copy(digits + first + 1, digits + n, out);
    }
    *out++ = '0';
    *out++ = '.';
    return std::copy(digits, digits + n, std::fill_n(out, -first - 1, '0'));
}

}  // namespace

char* write_shortest(char* out, float v) { return write_shortest_text(out, v); }
char* write_shortest(char* out, double v) { return write_shortest_text(out, v); }

char* write_fixed(char* out, float v, int decimals) {
    if (char* end = plain::write_fixed(out, v, decimals)) return end;
    const double a = std::fabs(static_cast<double>(v));
    if (!(a < 4294967296.0)) return write_shortest(out, v);
    // An integer for fmt to write, not fmt's own fixed notation ("{:.5f}"), which is far
    // slower. The product is exact (24 bits of the float times 10^decimals, at most 19 bits
    // besides its power of two), so rounding it to an integer rounds the value as printf does:
    // adding and taking away 2^52 rounds to nearest, ties to even, below 2^52; above it every
    // double is a whole number.
    static constexpr double kPow10[kMaxFixedDecimals + 1] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8};
    constexpr double k2To52 = 4503599627370496.0;
    const double scaled = a * kPow10[decimals];
    auto units = static_cast<std::uint64_t>(scaled < k2To52 ? (scaled + k2To52) - k2To52 : scaled);
    // No sign on a value that rounds to zero: "0", never "-0".
    if (units == 0) {
        *out = '0';
        return out + 1;
    }
    if (std::signbit(v)) *out++ = '-';
    // The digits where the text goes, then the point put in (or "0.0..." before them).
    char* end = fmt::format_to(out, FMT_COMPILE("{}"), units);
    const int n = static_cast<int>(end - out);
    if (n > decimals) {
        std::memmove(end - decimals + 1, end - decimals, static_cast<std::size_t>(decimals));
        end[-decimals] = '.';
        out = end + 1;
    } else {
        const int shift = 2 + decimals - n;
        std::memmove(out + shift, out, static_cast<std::size_t>(n));
        out[0] = '0';
        out[1] = '.';
        std::fill_n(out + 2, decimals - n, '0');
        out += shift + n;
    }
    while (out[-1] == '0') --out;
    return out[-1] == '.' ? out - 1 : out;
}

char* write_row(char* out, const float* values, const signed char* decimals, std::size_t n, char last) {
    if (n == 0) return out;
    for (std::size_t i = 0; i < n; ++i) {
        const float v = values[i];
        if (!std::isfinite(v)) return nullptr;
        out = decimals[i] > 0 ? write_fixed(out, v, decimals[i]) : write_shortest(out, v);
        *out++ = ' ';
    }
    out[-1] = last;
    return out;
}

double shortest_decimal_value(float v) {
    char buf[kMaxShortestChars];
    const char* end = write_shortest(buf, v);
    double out = 0.0;
    fast_float::from_chars(buf, end, out);
    return out;
}

const char* parse_number(const char* first, const char* last, double& value, int& decimals) {
    if (const char* end = plain::read(first, last, value, decimals)) return end;
    const auto r = fast_float::from_chars(first, last, value);
    if (r.ec != std::errc()) return nullptr;
    // The digits at the end: after a point they are the decimals, after nothing or a sign the
    // number is whole; an exponent (or "inf") is for printed_decimals.
    const char* digits = r.ptr;
    while (digits != first && static_cast<unsigned>(digits[-1] - '0') < 10) --digits;
    if (digits != first && digits[-1] == '.')
        decimals = static_cast<int>(r.ptr - digits);
    else if (digits == first || (digits - 1 == first && *first == '-'))
        decimals = 0;
    else
        decimals = printed_decimals(first, r.ptr);
    return r.ptr;
}

int printed_decimals(const char* p, const char* last) {
    int after_point = 0;
    while (p != last && *p != '.' && *p != 'e' && *p != 'E') ++p;
    if (p != last && *p == '.')
        for (++p; p != last && static_cast<unsigned>(*p - '0') < 10; ++p) ++after_point;
    long exponent = 0;
    if (p != last && (*p == 'e' || *p == 'E')) {
        ++p;
        const bool negative = p != last && *p == '-';
        if (p != last && (*p == '-' || *p == '+')) ++p;
        for (; p != last && static_cast<unsigned>(*p - '0') < 10 && exponent < 100000; ++p)
            exponent = exponent * 10 + (*p - '0');
        if (negative) exponent = -exponent;
    }
    const long d = after_point - exponent;
    return d < 0 ? 0 : (d > 1000 ? 1000 : static_cast<int>(d));
}

}  // namespace text
}  // namespace av
