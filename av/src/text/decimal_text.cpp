// Shortest decimal text by interval arithmetic in doubles, with every step that could be
// inexact checked and handed to std::to_chars when it is too close to call.
//
// A float v = m 2^e is read back from any decimal inside its rounding interval [v - h-, v + h+]
// (h = half the gap to the neighbouring float). Scaled by 10^q so that v has 9 or 10 digits
// before the point, the interval spans at least 4 integers; the shortest text is the multiple of
// the largest power of ten inside it, and among those the one closest to v (what std::to_chars
// prints, after Ryu: Adams, "Ryu: fast float-to-string conversion", PLDI 2018). Each scaled
// bound is one correctly rounded product (error below 2.5e-7 of a unit), so the integer parts
// are exact unless a bound lies within 1e-6 of an integer, and the closest candidate is exact
// unless v lies within 1e-6 of a midpoint: those cases (a few in a million) go to to_chars.
//
// A double needs 17 digits in general, more than double arithmetic can check this way; but
// motion files hold short decimals ("12.3456"), and a double's rounding interval (2^-52
// relative) holds at most one 15-digit decimal (spacing at least 10^-15 relative). So: round v
// to 15 digits, check in one correctly rounded division that the result reads back as v
// (Clinger's fast path: digits below 2^53 and a power of ten up to 10^22 are exact doubles),
// and drop trailing zeros; otherwise (16 or 17 digits needed) to_chars.
#include "text/decimal_text.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace av {
namespace text {

namespace {

constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                               1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// 10^-k rounded: good to 1e-16 relative, far inside the 1e-6 margin the float path keeps.
constexpr double kInversePow10[11] = {1e0, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};

constexpr std::uint64_t kPow10Int[20] = {1ull,
                                         10ull,
                                         100ull,
                                         1000ull,
                                         10000ull,
                                         100000ull,
                                         1000000ull,
                                         10000000ull,
                                         100000000ull,
                                         1000000000ull,
                                         10000000000ull,
                                         100000000000ull,
                                         1000000000000ull,
                                         10000000000000ull,
                                         100000000000000ull,
                                         1000000000000000ull,
                                         10000000000000000ull,
                                         100000000000000000ull,
                                         1000000000000000000ull,
                                         10000000000000000000ull};

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// value = digits x 10^exponent
struct Decimal {
    std::uint64_t digits;
    int exponent;
};

// floor(k log10 2) for |k| < 300.
int floor_log10_pow2(int k) { return (k * 1233) >> 12; }

// 2^k as a double, for normal results.
double pow2(int k) {
    const std::uint64_t bits = static_cast<std::uint64_t>(k + 1023) << 52;
    double d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
}

int digit_count(std::uint64_t c) {
    const int bits = 64 - __builtin_clzll(c | 1);
    const int t = (bits * 1233) >> 12;  // floor(log10 2^bits): the digits are t or t + 1
    return t + 1 - (c < kPow10Int[t] ? 1 : 0);
}

// The n decimal digits of c into out[0 .. n), two at a time from the end.
void write_digits(char* out, std::uint64_t c, int n) {
    char* p = out + n;
    while (c >= 100) {
        const std::size_t pair = static_cast<std::size_t>(c % 100) * 2;
        c /= 100;
        p -= 2;
        p[0] = kDigitPairs[pair];
        p[1] = kDigitPairs[pair + 1];
    }
    if (c >= 10) {
        const std::size_t pair = static_cast<std::size_t>(c) * 2;
        p[-2] = kDigitPairs[pair];
        p[-1] = kDigitPairs[pair + 1];
    } else {
        p[-1] = static_cast<char>('0' + c);
    }
}

// std::to_chars' layout of digits x 10^exponent: "%f" or "%e" style, whichever is shorter,
// fixed on a tie; exponents with at least two digits ("1e-05"). Digits go straight into `out`
// (a detour through a small buffer costs more than the arithmetic).
char* write_decimal(char* out, bool negative, Decimal d) {
    const int n = digit_count(d.digits);
    const int first = d.exponent + n - 1;  // power of ten of the first digit
    const int fixed_chars = d.exponent >= 0 ? n + d.exponent : (first >= 0 ? n + 1 : n + 1 - first);
    const int abs_first = first < 0 ? -first : first;
    const int exp_chars = n + (n > 1 ? 1 : 0) + 2 + (abs_first >= 100 ? 3 : 2);
    if (negative) *out++ = '-';
    if (fixed_chars <= exp_chars) {
        if (d.exponent >= 0) {
            write_digits(out, d.digits, n);
            out += n;
            for (int i = 0; i < d.exponent; ++i) *out++ = '0';
            return out;
        }
        if (first >= 0) {
            // Digits one place to the right, then the whole part moved back over the point.
            const int whole = first + 1;
            write_digits(out + 1, d.digits, n);
            for (int i = 0; i < whole; ++i) out[i] = out[i + 1];
            out[whole] = '.';
            return out + n + 1;
        }
        *out++ = '0';
        *out++ = '.';
        for (int i = 0; i < -first - 1; ++i) *out++ = '0';
        write_digits(out, d.digits, n);
        return out + n;
    }
    write_digits(out + 1, d.digits, n);
    out[0] = out[1];
    if (n > 1) {
        out[1] = '.';
        out += n + 1;
    } else {
        out += 1;
    }
    *out++ = 'e';
    *out++ = first < 0 ? '-' : '+';
    if (abs_first >= 100) *out++ = static_cast<char>('0' + abs_first / 100);
    const std::size_t pair = static_cast<std::size_t>(abs_first % 100) * 2;
    *out++ = kDigitPairs[pair];
    *out++ = kDigitPairs[pair + 1];
    return out;
}

// Shortest digits of a positive float, or false when the fast path cannot decide exactly.
bool shortest_float(float f, Decimal& out) {
    const double v = f;
    // Above 2^24 to_chars writes fixed-notation integers digit for digit, not shortest;
    // below 1e-13 the scale 10^q would not be an exact double.
    if (!(v >= 1e-13 && v < 16777216.0)) return false;
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    const int biased = static_cast<int>((bits >> 23) & 0xff);  // >= 1: v is normal here
    const std::uint32_t fraction = bits & 0x7fffff;
    const int e = biased - 150;  // v = (fraction + 2^23) 2^e
    const double half_up = pow2(e - 1);
    // At a power of two the float below is twice as close.
    const double half_down = (fraction == 0 && biased > 1) ? pow2(e - 2) : half_up;
    // Six digits or fewer (what files with a few decimals hold): the interval (at most 1.2e-7
    // of v wide) holds at most one 6-digit decimal (spaced at least 1e-6 of v apart), so v
    // rounded to 6 digits is the answer when anything that short is. It is if it reads back as
    // f, through a correctly rounded double that is not a float midpoint (where double then
    // float rounding could differ from strtof's single rounding).
    {
        int q6 = 5 - floor_log10_pow2(e + 23);  // v 10^q6 in [1e5, 2e6); q6 in -2 .. 19
        const auto scaled = [&](int q) { return q >= 0 ? v * kPow10[q] : v / kPow10[-q]; };
        double p6 = scaled(q6);
        if (p6 >= 1e6) p6 = scaled(--q6);
        const auto c = static_cast<std::int64_t>(p6 + 0.5);
        const double cd = static_cast<double>(c);
        const double back = q6 >= 0 ? cd / kPow10[q6] : cd * kPow10[-q6];
        if (static_cast<float>(back) == f && back != v - half_down && back != v + half_up) {
            auto digits = static_cast<std::uint64_t>(c);
            int exponent = -q6;
            while (digits % 10 == 0) {
                digits /= 10;
                ++exponent;
            }
            out = {digits, exponent};
            return true;
        }
    }
    const int q = 8 - floor_log10_pow2(e + 23);  // v 10^q in [1e8, 2e9); q in 2 .. 22
    const double scale = kPow10[q];
    const double s = v * scale;
    const double lo_bound = (v - half_down) * scale;  // v -+ h are exact doubles
    const double hi_bound = (v + half_up) * scale;
    constexpr double kTooClose = 1e-6;
    // Signed conversions: everything here is below 2^32, and the unsigned ones cost branches.
    const auto lo_whole = static_cast<std::int64_t>(lo_bound);
    const auto hi_whole = static_cast<std::int64_t>(hi_bound);
    const double lo_frac = lo_bound - static_cast<double>(lo_whole);
    const double hi_frac = hi_bound - static_cast<double>(hi_whole);
    if (lo_frac < kTooClose || lo_frac > 1.0 - kTooClose || hi_frac < kTooClose || hi_frac > 1.0 - kTooClose)
        return false;
    std::uint64_t lo = static_cast<std::uint64_t>(lo_whole) + 1, hi = static_cast<std::uint64_t>(hi_whole);
    if (lo > hi) return false;
    // The interval spans 4 to 240 units, so the answer is mostly 10 or 100 units wide: those two
    // levels without a branch, the rare rounder numbers (0.5, 90) by the loop.
    const std::uint64_t lo1 = (lo + 9) / 10, hi1 = hi / 10, lo2 = (lo + 99) / 100, hi2 = hi / 100;
    const bool level1 = lo1 <= hi1, level2 = lo2 <= hi2;
    int z = level2 ? 2 : (level1 ? 1 : 0);
    lo = level2 ? lo2 : (level1 ? lo1 : lo);
    hi = level2 ? hi2 : (level1 ? hi1 : hi);
    if (level2) {
        for (;;) {
            const std::uint64_t next_lo = (lo + 9) / 10, next_hi = hi / 10;
            if (next_lo > next_hi) break;
            lo = next_lo;
            hi = next_hi;
            ++z;
        }
    }
    const double x = s * kInversePow10[z];
    const auto x_whole = static_cast<std::int64_t>(x);
    const double x_frac = x - static_cast<double>(x_whole);
    if (std::fabs(x_frac - 0.5) < kTooClose) return false;
    std::uint64_t r = static_cast<std::uint64_t>(x_whole) + (x_frac > 0.5 ? 1 : 0);
    if (r < lo) r = lo;
    if (r > hi) r = hi;
    out = {r, z - q};
    return true;
}

// Shortest digits of a positive double that has at most 15 significant digits, else false.
bool shortest_double(double v, Decimal& out) {
    // 1e-7 .. 1e15: the scale is an exact power of ten, and fixed notation never needs the
    // exact-integer form to_chars uses beyond 2^53.
    if (!(v >= 1e-7 && v < 1e15)) return false;
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    const int binary_exponent = static_cast<int>((bits >> 52) & 0x7ff) - 1023;
    int q = 14 - floor_log10_pow2(binary_exponent);  // v 10^q in [1e14, 2e15)
    double s = v * kPow10[q];
    if (s >= 1e15) s = v * kPow10[--q];
    const auto c = static_cast<std::int64_t>(s + 0.5);  // below 2^51
    if (static_cast<double>(c) / kPow10[q] != v) return false;
    auto digits = static_cast<std::uint64_t>(c);
    int exponent = -q;
    if (digits % 100000000 == 0) {
        digits /= 100000000;
        exponent += 8;
    }
    if (digits % 10000 == 0) {
        digits /= 10000;
        exponent += 4;
    }
    if (digits % 100 == 0) {
        digits /= 100;
        exponent += 2;
    }
    if (digits % 10 == 0) {
        digits /= 10;
        exponent += 1;
    }
    out = {digits, exponent};
    return true;
}

double value_of(Decimal d) {
    const double digits = static_cast<double>(static_cast<std::int64_t>(d.digits));  // below 2^31: exact
    return d.exponent >= 0 ? digits * kPow10[d.exponent] : digits / kPow10[-d.exponent];
}

}  // namespace

char* write_shortest(char* out, float v) {
    if (v == 0.0f) {
        if (std::signbit(v)) *out++ = '-';
        *out++ = '0';
        return out;
    }
    Decimal d;
    if (shortest_float(std::fabs(v), d)) return write_decimal(out, v < 0.0f, d);
    return std::to_chars(out, out + kMaxShortestChars, v).ptr;
}

char* write_shortest(char* out, double v) {
    if (v == 0.0) {
        if (std::signbit(v)) *out++ = '-';
        *out++ = '0';
        return out;
    }
    Decimal d;
    if (shortest_double(std::fabs(v), d)) return write_decimal(out, v < 0.0, d);
    return std::to_chars(out, out + kMaxShortestChars, v).ptr;
}

char* write_shortest_row(char* out, const float* values, std::size_t n, char last) {
    for (std::size_t i = 0; i < n; ++i) {
        const float v = values[i];
        if (!std::isfinite(v)) return nullptr;
        out = write_shortest(out, v);
        *out++ = i + 1 < n ? ' ' : last;
    }
    return out;
}

namespace {

constexpr std::uint32_t kPow10U32[9] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000};

// The 8 decimal digits of x < 10^8 as byte values 0..9, the first digit in the lowest byte
// (memory order on a little-endian machine; the shifts make it so on any): two 4-digit
// lanes, split into four 2-digit and eight 1-digit lanes by multiplications that stay inside
// their lanes (y / 100 = y 5243 >> 19 for y < 10^4, y / 10 = y 103 >> 10 for y < 100).
inline std::uint64_t eight_digit_bytes(std::uint32_t x) {
    std::uint64_t v = static_cast<std::uint64_t>(x / 10000) | static_cast<std::uint64_t>(x % 10000) << 32;
    const std::uint64_t hundreds = ((v * 5243) >> 19) & 0x0000007F0000007Full;
    v = hundreds | (v - hundreds * 100) << 16;
    const std::uint64_t tens = ((v * 103) >> 10) & 0x000F000F000F000Full;
    return tens | (v - tens * 10) << 8;
}

constexpr std::uint64_t kAsciiZeros = 0x3030303030303030ull;

// The 8 bytes of `chars` (first char lowest) at out[0 .. 8), in one store: built byte by byte
// on the stack, the 8-byte copy would wait for the byte stores (no store forwarding).
inline void store8(char* out, std::uint64_t chars) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    chars = __builtin_bswap64(chars);
#endif
    std::memcpy(out, &chars, sizeof chars);
}

// write_fixed's work, inlined into the row loop, without a branch that depends on the digits
// (only one on the value's size): sign, whole part and fraction are each written as 8 bytes at
// once (the caller's buffer has room: at most 18 bytes are touched), and the pointer advanced
// by their real lengths.
inline char* write_fixed_inline(char* out, float v, int decimals) {
    const double a = std::fabs(static_cast<double>(v));
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    constexpr double kShift = 6755399441055744.0;  // 1.5 x 2^52: adding it rounds to an integer
    // Most motion values: whole part and fraction together as one number of at most 8 digits
    // (a 5-decimal angle below 1000), one digit conversion instead of two. Exact: a float has
    // 24 significant bits and 10^decimals at most 19 besides its factor 2^decimals, so a x
    // 10^decimals is an exact double; rounding it to even is rounding its fraction to even
    // (the whole part times 10^decimals is an even integer), the same digits as below.
    const double scaled_all = a * kPow10[decimals];
    if (decimals < kMaxFixedDecimals && scaled_all < 99999999.5) {
        const auto total = static_cast<std::uint32_t>((scaled_all + kShift) - kShift);
        // Bytes 0 .. 7 - decimals the whole part (at least its last digit kept), the rest the
        // fraction.
        const std::uint64_t digits = eight_digit_bytes(total);
        const int whole_bytes = kMaxFixedDecimals - decimals;
        const int leading_zeros = __builtin_ctzll(digits | (1ull << (8 * (whole_bytes - 1)))) / 8;
        *out = '-';
        out += (bits >> 31) & static_cast<std::uint32_t>(total != 0);
        const std::uint64_t chars = digits | kAsciiZeros;
        store8(out, chars >> (8 * leading_zeros));
        out += whole_bytes - leading_zeros;
        const std::uint64_t frac_digits = digits >> (8 * whole_bytes);
        *out = '.';
        store8(out + 1, chars >> (8 * whole_bytes));
        const int significant = frac_digits ? (71 - __builtin_clzll(frac_digits)) / 8 : 0;
        return out + (significant ? significant + 1 : 0);
    }
    if (!(a < 4294967296.0)) return write_shortest(out, v);
    // Whole and fraction apart, both exact: the fraction of a float has at most 24 bits, so it
    // times 10^decimals (at most 27 bits) is an exact double and its rounding is the rounding
    // of the exact value. With decimals >= 1, ties to even on the fraction's digits are ties to
    // even on the whole number's (10^decimals is even).
    const auto whole_int = static_cast<std::uint32_t>(a);
    const double scaled = ((a - static_cast<double>(whole_int)) * kPow10[decimals] + kShift) - kShift;
    const std::uint32_t unit = kPow10U32[decimals];
    auto frac_part = static_cast<std::uint32_t>(scaled);
    const std::uint32_t carry = frac_part >= unit ? 1 : 0;  // the fraction rounded up to 1
    frac_part -= carry * unit;
    const std::uint64_t int_part = static_cast<std::uint64_t>(whole_int) + carry;
    // No sign on a value that rounds to zero: "0", never "-0".
    *out = '-';
    out += (bits >> 31) & static_cast<std::uint32_t>((int_part | frac_part) != 0);
    if (int_part < 100000000) {
        // The whole part's digits without its leading zeros, at least one digit.
        const std::uint64_t digits = eight_digit_bytes(static_cast<std::uint32_t>(int_part));
        const int leading_zeros = __builtin_ctzll(digits | (1ull << 56)) / 8;
        store8(out, (digits | kAsciiZeros) >> (8 * leading_zeros));
        out += 8 - leading_zeros;
    } else {
        const int n = digit_count(int_part);
        write_digits(out, int_part, n);
        out += n;
    }
    // The fraction as 8 digits (scaled up from `decimals`), then cut after its last non-zero
    // digit; no point when it has none.
    const std::uint64_t frac_digits = eight_digit_bytes(frac_part * kPow10U32[kMaxFixedDecimals - decimals]);
    *out = '.';
    store8(out + 1, frac_digits | kAsciiZeros);
    const int significant = frac_digits ? (71 - __builtin_clzll(frac_digits)) / 8 : 0;
    return out + (significant ? significant + 1 : 0);
}

}  // namespace

char* write_fixed(char* out, float v, int decimals) { return write_fixed_inline(out, v, decimals); }

char* write_row(char* out, const float* values, const signed char* decimals, std::size_t n, char last) {
    if (n == 0) return out;
    for (std::size_t i = 0; i < n; ++i) {
        const float v = values[i];
        if (!std::isfinite(v)) return nullptr;
        out = decimals[i] > 0 ? write_fixed_inline(out, v, decimals[i]) : write_shortest(out, v);
        *out++ = ' ';
    }
    out[-1] = last;
    return out;
}

double shortest_decimal_value(float v) {
    Decimal d;
    if (v != 0.0f && shortest_float(std::fabs(v), d)) {
        // d.exponent is in -22 .. 6 and d.digits below 2^31: one correctly rounded operation,
        // the nearest double, as strtod gives.
        const double a = value_of(d);
        return v < 0.0f ? -a : a;
    }
    if (v == 0.0f) return static_cast<double>(v);
    char buf[kMaxShortestChars];
    const char* end = std::to_chars(buf, buf + sizeof buf, v).ptr;
    double out = 0.0;
    std::from_chars(buf, end, out);
    return out;
}

const char* parse_plain_decimal(const char* first, const char* last, double& value) {
    int decimals = 0;
    return parse_plain_decimal(first, last, value, decimals);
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

namespace {

// The 8 bytes at p, the first in the lowest byte.
inline std::uint64_t load8(const char* p) {
    std::uint64_t w;
    std::memcpy(&w, p, sizeof w);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    w = __builtin_bswap64(w);
#endif
    return w;
}

// Bytes of `w` minus '0', and the high bit set in each byte that is not a digit. Borrows and
// carries run only from a non-digit byte into the ones after it, so the first non-digit
// (the lowest high bit) is found exactly, and the digits before it are exact.
inline std::uint64_t digit_values(std::uint64_t w) { return w - kAsciiZeros; }
inline std::uint64_t non_digits(std::uint64_t values) {
    return (values | (values + 0x7676767676767676ull)) & 0x8080808080808080ull;
}

// The number written by the first n (0 .. 7) digit values of `values` (first digit lowest).
inline std::uint64_t leading_digits_value(std::uint64_t values, int n) {
    // The n digits moved to the top bytes, zeros (leading zeros of the number) below them.
    std::uint64_t v = (values << (8 * (7 - n))) << 8;
    v = v * 10 + (v >> 8);  // byte 2k: the 2-digit number of digits 2k, 2k + 1
    v = ((v & 0x000000FF000000FFull) * (100 + (1000000ull << 32)) +
         ((v >> 16) & 0x000000FF000000FFull) * (1 + (10000ull << 32))) >>
        32;
    return v;
}

}  // namespace

const char* parse_plain_decimal(const char* p, const char* last, double& value, int& decimals_out) {
    const bool negative = p != last && *p == '-';
    if (negative) ++p;
    // Up to 7 digits before the point and 7 after (what motion files hold), 8 bytes at a time:
    // the same digits, decimals and division as the loop below, without a branch per char.
    if (last - p >= 16) {
        const std::uint64_t whole_values = digit_values(load8(p));
        const std::uint64_t whole_stop = non_digits(whole_values);
        if (whole_stop) {
            const int whole_digits = __builtin_ctzll(whole_stop) / 8;
            const char* q = p + whole_digits;
            std::uint64_t m = leading_digits_value(whole_values, whole_digits);
            int decimals = 0;
            bool plain = whole_digits > 0;
            if (*q == '.') {
                const std::uint64_t frac_values = digit_values(load8(q + 1));
                const std::uint64_t frac_stop = non_digits(frac_values);
                decimals = __builtin_ctzll(frac_stop | (1ull << 63)) / 8;  // 7: maybe more, checked below
                m = m * kPow10Int[decimals] + leading_digits_value(frac_values, decimals);
                q += 1 + decimals;
                plain = (whole_digits > 0 || decimals > 0) && frac_stop != 0;
            }
            if (plain) {
                if (*q == 'e' || *q == 'E') return nullptr;
                double v = static_cast<double>(m);
                if (decimals) v /= kPow10[decimals];
                value = negative ? -v : v;
                decimals_out = decimals;
                return q;
            }
            // 8 or more decimals, or no digits at all: the loop decides.
        }
    }
    std::uint64_t m = 0;
    int digits = 0;
    while (p != last && static_cast<unsigned>(*p - '0') < 10) {
        m = m * 10 + static_cast<unsigned>(*p - '0');
        ++digits;
        ++p;
    }
    int decimals = 0;
    if (p != last && *p == '.') {
        ++p;
        const char* const first_decimal = p;
        while (p != last && static_cast<unsigned>(*p - '0') < 10) {
            m = m * 10 + static_cast<unsigned>(*p - '0');
            ++p;
        }
        decimals = static_cast<int>(p - first_decimal);
        digits += decimals;
    }
    if (digits == 0 || digits > 19 || decimals > 22 || m > (std::uint64_t{1} << 53)) return nullptr;
    if (p != last && (*p == 'e' || *p == 'E')) return nullptr;
    double v = static_cast<double>(m);
    if (decimals) v /= kPow10[decimals];
    value = negative ? -v : v;
    decimals_out = decimals;
    return p;
}

}  // namespace text
}  // namespace av
