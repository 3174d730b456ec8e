#include "text/plain_decimal.hpp"

#include <cmath>
#include <cstring>

namespace av {
namespace text {
namespace plain {

namespace {

constexpr std::uint64_t kAsciiZeros = 0x3030303030303030ull;
constexpr double kPow10[8] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7};
constexpr std::uint64_t kPow10Int[8] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000};

// The 8 bytes at p, the first in the lowest byte.
std::uint64_t load8(const char* p) {
    std::uint64_t w;
    std::memcpy(&w, p, sizeof w);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    w = __builtin_bswap64(w);
#endif
    return w;
}

// The 8 bytes of `chars` (first char lowest) at out[0 .. 8), in one store.
void store8(char* out, std::uint64_t chars) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    chars = __builtin_bswap64(chars);
#endif
    std::memcpy(out, &chars, sizeof chars);
}

// The high bit of each byte of `values` (bytes minus '0') that is not a digit. Borrows and
// carries run only from a non-digit byte into the ones after it, so the first non-digit is
// found exactly.
std::uint64_t non_digits(std::uint64_t values) {
    return (values | (values + 0x7676767676767676ull)) & 0x8080808080808080ull;
}

// The number written by the first n (0 .. 7) digit values of `values` (first digit lowest):
// the digits moved to the top bytes, then pairs, then fours joined by multiplications.
std::uint64_t leading_digits_value(std::uint64_t values, int n) {
    std::uint64_t v = (values << (8 * (7 - n))) << 8;
    v = v * 10 + (v >> 8);
    return ((v & 0x000000FF000000FFull) * (100 + (1000000ull << 32)) +
            ((v >> 16) & 0x000000FF000000FFull) * (1 + (10000ull << 32))) >>
           32;
}

// The 8 decimal digits of x < 10^8 as byte values 0..9, the first digit in the lowest byte:
// two 4-digit lanes split into 2-digit and 1-digit lanes by multiplications that stay inside
// their lanes (y / 100 = y 5243 >> 19 for y < 10^4, y / 10 = y 103 >> 10 for y < 100).
std::uint64_t eight_digit_bytes(std::uint32_t x) {
    std::uint64_t v = static_cast<std::uint64_t>(x / 10000) | static_cast<std::uint64_t>(x % 10000) << 32;
    const std::uint64_t hundreds = ((v * 5243) >> 19) & 0x0000007F0000007Full;
    v = hundreds | (v - hundreds * 100) << 16;
    const std::uint64_t tens = ((v * 103) >> 10) & 0x000F000F000F000Full;
    return tens | (v - tens * 10) << 8;
}

}  // namespace

const char* read(const char* p, const char* last, double& value, int& decimals) {
    const bool negative = p != last && *p == '-';
    if (negative) ++p;
    if (last - p < 16) return nullptr;
    const std::uint64_t whole_values = load8(p) - kAsciiZeros;
    const std::uint64_t whole_stop = non_digits(whole_values);
    if (!whole_stop) return nullptr;  // 8 or more digits before the point
    const int whole_digits = __builtin_ctzll(whole_stop) / 8;
    const char* q = p + whole_digits;
    std::uint64_t m = leading_digits_value(whole_values, whole_digits);
    int after = 0;
    bool plain = whole_digits > 0;
    if (*q == '.') {
        const std::uint64_t frac_values = load8(q + 1) - kAsciiZeros;
        const std::uint64_t frac_stop = non_digits(frac_values);
        after = __builtin_ctzll(frac_stop | (1ull << 63)) / 8;
        m = m * kPow10Int[after] + leading_digits_value(frac_values, after);
        q += 1 + after;
        plain = (whole_digits > 0 || after > 0) && frac_stop != 0;
    }
    if (!plain || *q == 'e' || *q == 'E') return nullptr;
    // At most 14 digits and 7 decimals: one correctly rounded division, the nearest double.
    double v = static_cast<double>(m);
    if (after) v /= kPow10[after];
    value = negative ? -v : v;
    decimals = after;
    return q;
}

char* write_fixed(char* out, float v, int decimals) {
    if (decimals < 1 || decimals > 7) return nullptr;
    // a x 10^decimals is an exact double (24 bits of the float, at most 17 of 10^decimals
    // besides its power of two), so rounding it to an integer, to even, rounds as printf does.
    const double scaled = std::fabs(static_cast<double>(v)) * kPow10[decimals];
    if (!(scaled < 99999999.5)) return nullptr;
    constexpr double kShift = 6755399441055744.0;  // 1.5 x 2^52: adding it rounds to an integer
    const auto total = static_cast<std::uint32_t>((scaled + kShift) - kShift);
    // Bytes 0 .. 7 - decimals hold the whole part (its last digit always kept), the rest the
    // fraction; each is stored as 8 bytes at once and the pointer moved by its real length.
    const std::uint64_t digits = eight_digit_bytes(total);
    const int whole_bytes = 8 - decimals;
    const int leading_zeros = __builtin_ctzll(digits | (1ull << (8 * (whole_bytes - 1)))) / 8;
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    *out = '-';
    out += (bits >> 31) & static_cast<std::uint32_t>(total != 0);  // "0", never "-0"
    const std::uint64_t chars = digits | kAsciiZeros;
    store8(out, chars >> (8 * leading_zeros));
    out += whole_bytes - leading_zeros;
    const std::uint64_t frac_digits = digits >> (8 * whole_bytes);
    *out = '.';
    store8(out + 1, chars >> (8 * whole_bytes));
    const int significant = frac_digits ? (71 - __builtin_clzll(frac_digits)) / 8 : 0;
    return out + (significant ? significant + 1 : 0);
}

}  // namespace plain
}  // namespace text
}  // namespace av
