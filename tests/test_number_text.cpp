// Decimal text (av/src/text/number_text.hpp, fmt and fast_float) against the standard library
// layout the files have always had: the same characters as std::to_chars, text that reads back
// exactly, and the same doubles as std::from_chars, on random values and on the edges (zeros,
// subnormals, extremes, ties, where the two layouts differ).
#include "text/number_text.hpp"

#include <catch2/catch.hpp>

#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

std::string std_text(float v) {
    char buf[64];
    return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}
std::string std_text(double v) {
    char buf[64];
    return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}
std::string our_text(float v) {
    char buf[av::text::kMaxShortestChars];
    return std::string(buf, av::text::write_shortest(buf, v));
}
std::string our_text(double v) {
    char buf[av::text::kMaxShortestChars];
    return std::string(buf, av::text::write_shortest(buf, v));
}
template <class T, class U>
bool same_bits(T a, U b) {
    static_assert(sizeof(T) == sizeof(U), "same size");
    return std::memcmp(&a, &b, sizeof a) == 0;
}

float float_of_bits(std::uint32_t b) {
    float f;
    std::memcpy(&f, &b, sizeof f);
    return f;
}
double double_of_bits(std::uint64_t b) {
    double d;
    std::memcpy(&d, &b, sizeof d);
    return d;
}

std::vector<float> float_cases() {
    std::vector<float> v = {0.0f,
                            -0.0f,
                            1.0f,
                            -1.0f,
                            0.1f,
                            0.2f,
                            0.3f,
                            1.5f,
                            2.5f,
                            100.0f,
                            1e5f,
                            1e-5f,
                            123456.0f,
                            16777215.0f,
                            16777216.0f,
                            16777218.0f,
                            1e7f,
                            3e8f,
                            1e-13f,
                            9.99e-14f,
                            1.0001e-13f,
                            std::numeric_limits<float>::denorm_min(),
                            -std::numeric_limits<float>::denorm_min(),
                            float_of_bits(0x007fffff),
                            FLT_MIN,
                            FLT_MAX,
                            -FLT_MAX,
                            33.3333f,
                            359.999f,
                            -179.5f,
                            0.0083f,
                            95.0f,
                            1e-7f};
    for (int e = -45; e <= 38; ++e) {
        v.push_back(std::pow(10.0f, static_cast<float>(e)));
        v.push_back(std::ldexp(1.0f, e));
        v.push_back(std::nextafter(std::ldexp(1.0f, e), 0.0f));
    }
    std::mt19937 rng(7);
    // Every bit pattern, uniformly: all exponents, signs and the subnormals.
    for (int i = 0; i < 300000; ++i) {
        const float f = float_of_bits(static_cast<std::uint32_t>(rng()));
        if (std::isfinite(f)) v.push_back(f);
    }
    // The range motion files live in, densely.
    std::uniform_real_distribution<float> angle(-720.0f, 720.0f);
    std::uniform_real_distribution<float> small(-1.0f, 1.0f);
    for (int i = 0; i < 200000; ++i) {
        v.push_back(angle(rng));
        v.push_back(small(rng) * 1e-3f);
    }
    return v;
}

}  // namespace

TEST_CASE("shortest float text is std::to_chars' text and reads back as the same float", "[number_text]") {
    std::size_t mismatches = 0;
    for (const float f : float_cases()) {
        const std::string ours = our_text(f);
        const std::string theirs = std_text(f);
        if (ours != theirs && ++mismatches < 10)
            FAIL_CHECK(std::hexfloat << f << ": " << ours << " vs " << theirs);
        // Back as a float directly, and the way the BVH reader does it (double, then float).
        const float back = std::strtof(ours.c_str(), nullptr);
        const double back_double = std::strtod(ours.c_str(), nullptr);
        if (!same_bits(back, f) || !same_bits(static_cast<float>(back_double), f)) {
            if (++mismatches < 10) FAIL_CHECK(std::hexfloat << f << " does not read back from " << ours);
        }
        // shortest_decimal_value is the double that text reads as.
        if (!same_bits(av::text::shortest_decimal_value(f), back_double) && ++mismatches < 10)
            FAIL_CHECK(std::hexfloat << f << ": shortest_decimal_value "
                                     << av::text::shortest_decimal_value(f) << " vs strtod " << back_double);
    }
    CHECK(mismatches == 0);
    CHECK(our_text(-0.0f) == "-0");
    CHECK(our_text(0.1f) == "0.1");
    CHECK(our_text(1e-5f) == "1e-05");
    CHECK(av::text::shortest_decimal_value(0.1f) == 0.1);
}

TEST_CASE("shortest double text is std::to_chars' text and reads back as the same double", "[number_text]") {
    std::vector<double> v = {0.0,
                             -0.0,
                             1.0,
                             0.1,
                             1e-7,
                             9.999999e-8,
                             1e15,
                             999999999999999.0,
                             123456789012345.6,
                             0.30000000000000004,
                             1.0 / 3.0,
                             2.0 / 3.0,
                             4.35,
                             33.3333,
                             -0.0083,
                             std::numeric_limits<double>::denorm_min(),
                             DBL_MIN,
                             DBL_MAX,
                             -DBL_MAX};
    std::mt19937_64 rng(11);
    for (int i = 0; i < 200000; ++i) {
        const double d = double_of_bits(rng());
        if (std::isfinite(d)) v.push_back(d);
        // Short decimals, as files hold them: up to 8 digits, 0 to 9 decimals.
        const long long m = static_cast<long long>(rng() % 200000001ULL) - 100000000LL;
        v.push_back(static_cast<double>(m) / std::pow(10.0, static_cast<double>(rng() % 10)));
    }
    std::size_t mismatches = 0;
    for (const double d : v) {
        const std::string ours = our_text(d);
        const std::string theirs = std_text(d);
        double back = 0.0;
        std::from_chars(ours.data(), ours.data() + ours.size(), back);
        if ((ours != theirs || !same_bits(back, d)) && ++mismatches < 10)
            FAIL_CHECK(std::hexfloat << d << ": " << ours << " vs " << theirs);
    }
    CHECK(mismatches == 0);
}

TEST_CASE("numbers read as std::from_chars reads them, with the decimals they print", "[number_text]") {
    const auto ours = [](const std::string& s, double& v) {
        int decimals = 0;
        const char* end = av::text::parse_number(s.data(), s.data() + s.size(), v, decimals);
        return end ? static_cast<long>(end - s.data()) : -1L;
    };
    double v = 0;
    CHECK(ours("12.5", v) == 4);
    CHECK(v == 12.5);
    CHECK(ours(".0083 1", v) == 5);
    CHECK(v == 0.0083);
    CHECK(ours("-0", v) == 2);
    CHECK((v == 0.0 && std::signbit(v)));
    CHECK(ours("7.", v) == 2);
    CHECK(v == 7.0);
    CHECK(ours("-12.25\t", v) == 6);
    CHECK(v == -12.25);
    CHECK(ours("1e-05", v) == 5);
    CHECK(v == 1e-05);
    // What from_chars refuses, the callers handle ('+') or report.
    for (const char* refused : {"+1", "-", ".", "", "abc", "e5"}) CHECK(ours(refused, v) == -1);
    for (const std::string s : {"2E3", "nan", "inf", "12345678901234567890", "0.00000000000000000000001",
                                "9007199254740993", "5e-320", "1.5e+2 x"}) {
        double theirs = 0;
        const auto r = std::from_chars(s.data(), s.data() + s.size(), theirs);
        const long n = ours(s, v);
        CHECK(n == static_cast<long>(r.ptr - s.data()));
        if (!std::isnan(theirs) && r.ec == std::errc()) CHECK(same_bits(v, theirs));
    }

    std::mt19937_64 rng(3);
    std::size_t mismatches = 0;
    for (int i = 0; i < 300000; ++i) {
        std::string s;
        if (rng() % 2) s += '-';
        const int whole = static_cast<int>(rng() % 8), decimals = static_cast<int>(rng() % 12);
        for (int k = 0; k < whole; ++k) s += static_cast<char>('0' + rng() % 10);
        if (decimals || rng() % 2) s += '.';
        for (int k = 0; k < decimals; ++k) s += static_cast<char>('0' + rng() % 10);
        if (rng() % 4 == 0) s += "e-" + std::to_string(rng() % 30);
        double mine = 0, theirs = 0;
        const long n = ours(s, mine);
        const auto r = std::from_chars(s.data(), s.data() + s.size(), theirs);
        const long their_n = r.ec == std::errc() ? static_cast<long>(r.ptr - s.data()) : -1L;
        if ((n != their_n || (n >= 0 && !same_bits(mine, theirs))) && ++mismatches < 10)
            FAIL_CHECK(s << ": " << mine << " vs " << theirs);
    }
    CHECK(mismatches == 0);
}

namespace {

// printf("%.*f") with its trailing zeros and a bare point dropped, "0" for a zero.
std::string printf_fixed_trimmed(float v, int decimals) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, static_cast<double>(v));
    std::string s = buf;
    if (s.find('.') != std::string::npos) {
        while (s.back() == '0') s.pop_back();
        if (s.back() == '.') s.pop_back();
    }
    if (s == "-0") s = "0";
    return s;
}

std::string fixed_text(float v, int decimals) {
    char buf[av::text::kMaxShortestChars];
    return std::string(buf, av::text::write_fixed(buf, v, decimals));
}

}  // namespace

TEST_CASE(
    "fixed decimals are printf's rounded digits without trailing zeros, and read back within half a unit",
    "[number_text]") {
    CHECK(fixed_text(12.5f, 3) == "12.5");
    CHECK(fixed_text(-0.25f, 5) == "-0.25");
    CHECK(fixed_text(3.0f, 4) == "3");
    CHECK(fixed_text(-0.0f, 4) == "0");
    CHECK(fixed_text(-0.00004f, 4) == "0");
    CHECK(fixed_text(0.00006f, 4) == "0.0001");
    CHECK(fixed_text(-0.48968297f, 5) == "-0.48968");
    CHECK(fixed_text(9.99999f, 3) == "10");
    CHECK(fixed_text(0.125f, 2) == "0.12");  // a tie: to even, as printf
    CHECK(fixed_text(0.375f, 2) == "0.38");
    CHECK(fixed_text(2.5f, 1) == "2.5");
    CHECK(fixed_text(1e10f, 3) == our_text(1e10f));  // beyond 2^32: the shortest text
    std::size_t mismatches = 0, far = 0;
    for (const float v : float_cases()) {
        if (!(std::fabs(v) < 4294967296.0f)) continue;
        for (int d = 1; d <= av::text::kMaxFixedDecimals; ++d) {
            const std::string ours = fixed_text(v, d);
            if (ours != printf_fixed_trimmed(v, d) && ++mismatches < 10)
                FAIL_CHECK(v << " with " << d << ": " << ours << " vs " << printf_fixed_trimmed(v, d));
            const double back = std::strtod(ours.c_str(), nullptr);
            // Half a unit of the last digit, and strtod's own rounding of the text.
            const double bound = 0.5 * std::pow(10.0, -d) + 4e-16 * std::fabs(static_cast<double>(v));
            if (std::fabs(back - static_cast<double>(v)) > bound && ++far < 10)
                FAIL_CHECK(v << " with " << d << " reads back as " << back);
        }
    }
    CHECK(mismatches == 0);
    CHECK(far == 0);
}

TEST_CASE("fixed decimals give printf's digits on both sides of eight digits in all (one conversion or two)",
          "[number_text]") {
    // Where whole part and fraction together reach 8 digits: the floats around that limit, and
    // around the ties just below it.
    std::size_t mismatches = 0;
    for (int d = 1; d < av::text::kMaxFixedDecimals; ++d) {
        const double limit = std::pow(10.0, av::text::kMaxFixedDecimals - d);
        for (const double at : {limit, limit - 0.5 * std::pow(10.0, -d), limit - 1.5 * std::pow(10.0, -d)}) {
            float v = std::nextafter(std::nextafter(static_cast<float>(at), 0.0f), 0.0f);
            for (int k = 0; k < 5; ++k, v = std::nextafter(v, INFINITY))
                for (const float s : {v, -v})
                    if (fixed_text(s, d) != printf_fixed_trimmed(s, d) && ++mismatches < 10)
                        FAIL_CHECK(s << " with " << d << ": " << fixed_text(s, d) << " vs "
                                     << printf_fixed_trimmed(s, d));
        }
    }
    CHECK(mismatches == 0);
}

TEST_CASE("a number's printed decimals count its exponent, and the reader counts them as well",
          "[number_text]") {
    const auto decimals = [](const std::string& s) {
        return av::text::printed_decimals(s.data(), s.data() + s.size());
    };
    CHECK(decimals("1.25") == 2);
    CHECK(decimals("7") == 0);
    CHECK(decimals("-7.") == 0);
    CHECK(decimals("1e-05") == 5);
    CHECK(decimals("1.5e2") == 0);
    CHECK(decimals("2.5E-3") == 4);
    CHECK(decimals("+.0083") == 4);
    CHECK(decimals("1.25e+1") == 1);
    for (const std::string s : {"12.5", ".0083", "-0", "7.", "-12.250", "3.14159265", "1e-05", "2.5E-3"}) {
        double v = 0;
        int d = -1;
        REQUIRE(av::text::parse_number(s.data(), s.data() + s.size(), v, d) != nullptr);
        CHECK(d == decimals(s));
    }
}

TEST_CASE("numbers inside a longer text read as std::from_chars reads them (the eight-byte path)",
          "[number_text]") {
    // With 16 readable chars after the number, plain decimals of up to 7 + 7 digits take the
    // path that reads 8 chars at a time; every other form goes on to fast_float.
    std::mt19937_64 rng(5);
    std::size_t mismatches = 0;
    for (int i = 0; i < 300000; ++i) {
        std::string s;
        if (rng() % 2) s += '-';
        const int whole = static_cast<int>(rng() % 10), decimals = static_cast<int>(rng() % 10);
        for (int k = 0; k < whole; ++k) s += static_cast<char>('0' + rng() % 10);
        if (decimals || rng() % 2) s += '.';
        for (int k = 0; k < decimals; ++k) s += static_cast<char>('0' + rng() % 10);
        if (rng() % 8 == 0) s += "e" + std::to_string(rng() % 30);
        const std::size_t length = s.size();
        s += rng() % 2 ? "                " : "\n12.5 7 -3.25 1 ";
        double mine = 0, theirs = 0;
        int printed = -1;
        const char* end = av::text::parse_number(s.data(), s.data() + s.size(), mine, printed);
        const auto r = std::from_chars(s.data(), s.data() + length, theirs);
        const long n = end ? static_cast<long>(end - s.data()) : -1L;
        const long their_n = r.ec == std::errc() ? static_cast<long>(r.ptr - s.data()) : -1L;
        const bool same =
            n == their_n &&
            (n < 0 || (same_bits(mine, theirs) && printed == av::text::printed_decimals(s.data(), end)));
        if (!same && ++mismatches < 10) FAIL_CHECK(s.substr(0, length) << ": " << mine << " vs " << theirs);
    }
    CHECK(mismatches == 0);
}
