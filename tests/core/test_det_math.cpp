// core/det_math: the project's own elementary functions (the same bits in the
// native and the WebAssembly build) against long double references (glibc's
// expl, sinl, ... with 11 more bits than a double), in ulps of the double
// result, over wide ranges and random arguments; and their special cases.
#include "core/det_math.hpp"
#include "core/rng.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace dm = pb::dmath;
constexpr double kInf = std::numeric_limits<double>::infinity();

// |got - ref| in units of the last place of ref rounded to double (subnormal
// ulps below 2^-1022)
double ulps(double got, long double ref) {
    const double r = static_cast<double>(ref);
    if (std::isinf(r) || std::isinf(got)) return got == r ? 0.0 : kInf;
    if (std::isnan(got)) return kInf;
    int e = 0;
    std::frexp(r, &e);
    const double ulp = std::ldexp(1.0, std::max(e - 53, -1074));
    return static_cast<double>(std::fabs(static_cast<long double>(got) - ref) / ulp);
}

struct Range {
    double lo, hi;
    bool log_scale;  // draw |x| log-uniformly in [lo, hi], either sign if signed
    bool both_signs = false;
};

// The largest error over n random arguments in the range (and its argument).
double worst_error(const std::function<double(double)>& f, const std::function<long double(long double)>& ref,
                   const Range& range, int n, double& where) {
    pb::Rng rng(11);
    double worst = 0.0;
    for (int i = 0; i < n; ++i) {
        const double u = rng.uniform();
        double x = range.log_scale ? std::exp(std::log(range.lo) + u * (std::log(range.hi) - std::log(range.lo)))
                                   : range.lo + u * (range.hi - range.lo);
        if (range.both_signs && rng.uniform() < 0.5) x = -x;
        const double e = ulps(f(x), ref(x));
        if (e > worst) {
            worst = e;
            where = x;
        }
    }
    return worst;
}

void check_accuracy(const char* name, const std::function<double(double)>& f,
                    const std::function<long double(long double)>& ref, const Range& range, double bound,
                    int n = 200000) {
    double where = 0.0;
    const double worst = worst_error(f, ref, range, n, where);
    std::ostringstream text;
    text << name << " on " << (range.both_signs ? "+-" : "") << "[" << range.lo << ", " << range.hi << "]"
         << (range.log_scale ? " (log-uniform)" : "") << ": largest error " << worst << " ulp at " << where;
    MESSAGE(text.str());
    CHECK_MESSAGE(worst <= bound, text.str());
}

}  // namespace

// The bound: 1 ulp. Measured maxima (200 000 arguments per range, docs/architecture.md):
// exp 0.51 (0.73 for subnormal results, rounded twice), expm1 0.66, log 0.50,
// pow 0.59 (0.74 subnormal), sin 0.85, cos 0.82, acos 0.61, cbrt 0.50.
TEST_CASE("det_math: exp and expm1 within 1 ulp of the true value") {
    auto ref_exp = [](long double x) { return expl(x); };
    check_accuracy("exp", [](double x) { return dm::exp(x); }, ref_exp, {-745.0, 709.78, false}, 1.0);
    check_accuracy("exp", [](double x) { return dm::exp(x); }, ref_exp, {-1.0, 1.0, false}, 1.0);
    check_accuracy("exp", [](double x) { return dm::exp(x); }, ref_exp, {1e-300, 700.0, true, true}, 1.0);
    auto ref_expm1 = [](long double x) { return expm1l(x); };
    check_accuracy("expm1", [](double x) { return dm::expm1(x); }, ref_expm1, {-50.0, 50.0, false}, 1.0);
    check_accuracy("expm1", [](double x) { return dm::expm1(x); }, ref_expm1, {-0.1, 0.1, false}, 1.0);
    check_accuracy("expm1", [](double x) { return dm::expm1(x); }, ref_expm1, {1e-300, 700.0, true, true}, 1.0);
    // exp_expm1 gives expm1's value, and exp's (or 1 + expm1 within 1 ulp for |x| <= 1/32)
    pb::Rng rng(5);
    for (int i = 0; i < 20000; ++i) {
        const double x = (rng.uniform() - 0.5) * (i % 2 ? 0.1 : 100.0);
        double e, em1;
        dm::exp_expm1(x, e, em1);
        CHECK(em1 == dm::expm1(x));
        if (std::abs(x) > 0.03125) CHECK(e == dm::exp(x));
        CHECK(ulps(e, expl(x)) <= 1.0);
    }
}

TEST_CASE("det_math: log and pow within 1 ulp of the true value") {
    auto ref_log = [](long double x) { return logl(x); };
    check_accuracy("log", [](double x) { return dm::log(x); }, ref_log, {1e-320, 1e308, true}, 1.0);
    check_accuracy("log", [](double x) { return dm::log(x); }, ref_log, {0.5, 2.0, false}, 1.0);
    check_accuracy("log", [](double x) { return dm::log(x); }, ref_log, {0.999, 1.001, false}, 1.0);
    // Schiller-Naumann's Re^0.687 over every Reynolds number a run meets, and beyond
    const long double y687 = 0.687;  // the double 0.687, exactly
    check_accuracy("pow(x, 0.687)", [](double x) { return dm::pow(x, 0.687); },
                   [&](long double x) { return powl(x, y687); }, {1e-12, 1e6, true}, 1.0);
    for (const double y : {-2.5, 0.5, 3.0, 1.0 / 3.0, 17.25}) {
        const long double yl = y;
        check_accuracy(("pow(x, " + std::to_string(y) + ")").c_str(), [y](double x) { return dm::pow(x, y); },
                       [yl](long double x) { return powl(x, yl); }, {1e-15, 1e15, true}, 1.0, 50000);
    }
    check_accuracy("pow(2, y)", [](double y) { return dm::pow(2.0, y); },
                   [](long double y) { return powl(2.0L, y); }, {-1074.0, 1023.9, false}, 1.0, 50000);
}

TEST_CASE("det_math: sin, cos and sin_cos within 1 ulp, also for huge arguments") {
    auto ref_sin = [](long double x) { return sinl(x); };
    auto ref_cos = [](long double x) { return cosl(x); };
    check_accuracy("sin", [](double x) { return dm::sin(x); }, ref_sin, {-10.0, 10.0, false}, 1.0);
    check_accuracy("cos", [](double x) { return dm::cos(x); }, ref_cos, {-10.0, 10.0, false}, 1.0);
    // Cody-Waite's range and beyond it (Payne-Hanek), up to the largest doubles
    check_accuracy("sin", [](double x) { return dm::sin(x); }, ref_sin, {-2e6, 2e6, false}, 1.0);
    check_accuracy("sin", [](double x) { return dm::sin(x); }, ref_sin, {1e-300, 1.7e308, true, true}, 1.0);
    check_accuracy("cos", [](double x) { return dm::cos(x); }, ref_cos, {1e-300, 1.7e308, true, true}, 1.0);
    // next to multiples of pi/2, where the reduction cancels the most
    double worst = 0.0;
    for (int n = 1; n < 2000000; n = n * 3 / 2 + 1)
        for (int d = -3; d <= 3; ++d) {
            const double x = std::nextafter(double(n) * 1.5707963267948966, d < 0 ? 0.0 : kInf) +
                             double(d) * std::ldexp(1.0, std::ilogb(double(n)) - 51);
            worst = std::max({worst, ulps(dm::sin(x), sinl(x)), ulps(dm::cos(x), cosl(x))});
        }
    MESSAGE("sin and cos next to n pi/2: largest error " << worst << " ulp");
    CHECK(worst <= 1.0);
    pb::Rng rng(7);
    for (int i = 0; i < 20000; ++i) {
        const double x = (rng.uniform() - 0.5) * (i % 3 ? 20.0 : 1e9);
        double s, c;
        dm::sin_cos(x, s, c);
        CHECK(s == dm::sin(x));
        CHECK(c == dm::cos(x));
    }
}

TEST_CASE("det_math: sin_cos_turns within 2.5e-16 of sin and cos of 2 pi t, exact at the quarter turns") {
    // the reference: 2 pi t in long double (t is exact; the product and sinl
    // add below 1e-18 at |t| <= 100)
    const long double two_pi = 6.283185307179586476925286766559L;
    pb::Rng rng(5);
    double worst = 0.0, worst_t = 0.0;
    auto check_at = [&](double t) {
        double s, c;
        dm::sin_cos_turns(t, s, c);
        const long double a = two_pi * static_cast<long double>(t);
        const double e = static_cast<double>(std::max(std::fabs(s - sinl(a)), std::fabs(c - cosl(a))));
        if (e > worst) {
            worst = e;
            worst_t = t;
        }
    };
    for (int i = 0; i < 200000; ++i) check_at((rng.uniform() - 0.5) * (i % 2 ? 2.0 : 200.0));
    for (int i = 0; i < 20000; ++i) check_at(std::ldexp(rng.uniform(), -int(i % 60)));  // small phases
    for (int j = -256; j <= 256; ++j)  // next to the table's points, both sides of each
        for (double d : {-1e-9, -1e-15, 1e-15, 1e-9}) check_at(j / 64.0 + d);
    MESSAGE("sin_cos_turns: largest error " << worst << " at t = " << worst_t);
    CHECK(worst <= 2.5e-16);
    // a small phase keeps its relative accuracy (the table's first entry is 0, 1)
    double s, c;
    dm::sin_cos_turns(1e-10, s, c);
    CHECK(ulps(s, sinl(two_pi * 1e-10L)) <= 1.0);
    for (int q = -8; q <= 8; ++q) {  // quarter turns: 0, +-1 exactly
        dm::sin_cos_turns(0.25 * q, s, c);
        const int m = ((q % 4) + 4) % 4;
        CHECK(s == (m == 1 ? 1.0 : m == 3 ? -1.0 : 0.0));
        CHECK(c == (m == 0 ? 1.0 : m == 2 ? -1.0 : 0.0));
    }
    dm::sin_cos_turns(std::numeric_limits<double>::quiet_NaN(), s, c);
    CHECK((std::isnan(s) && std::isnan(c)));
    dm::sin_cos_turns(kInf, s, c);
    CHECK((std::isnan(s) && std::isnan(c)));
    dm::sin_cos_turns(1e300, s, c);  // no fraction left: finite, on the circle
    CHECK(std::abs(s * s + c * c - 1.0) < 1e-15);
}

TEST_CASE("det_math: sin_cos_turns of an array gives each phase's sin_cos_turns bit for bit") {
    // two phases a vector's lanes: odd counts, and a lane out of the table's
    // range (huge, infinite, NaN) beside an ordinary one
    pb::Rng rng(11);
    std::vector<double> t;
    for (int i = 0; i < 4001; ++i) t.push_back((rng.uniform() - 0.5) * (i % 3 ? 40.0 : 4e6));
    for (double odd : {1e300, kInf, -kInf, std::numeric_limits<double>::quiet_NaN(), 0x1p44, -0.0, 0.25})
        t.insert(t.begin() + 2 * int(t.size() / 7), odd);
    for (std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(2), std::size_t(3), t.size()}) {
        std::vector<double> s(n, 7.0), c(n, 7.0);
        dm::sin_cos_turns(t.data(), s.data(), c.data(), n);
        std::size_t differ = 0;
        for (std::size_t k = 0; k < n; ++k) {
            double sk, ck;
            dm::sin_cos_turns(t[k], sk, ck);
            differ += std::memcmp(&sk, &s[k], sizeof sk) != 0 || std::memcmp(&ck, &c[k], sizeof ck) != 0;
        }
        CAPTURE(n);
        CHECK(differ == 0);
    }
}

TEST_CASE("det_math: acos and cbrt within 1 ulp of the true value") {
    check_accuracy("acos", [](double x) { return dm::acos(x); }, [](long double x) { return acosl(x); },
                   {-1.0, 1.0, false}, 1.0);
    check_accuracy("acos", [](double x) { return dm::acos(x); }, [](long double x) { return acosl(x); },
                   {1e-12, 1.0, true, true}, 1.0);
    auto ref_cbrt = [](long double x) { return cbrtl(x); };
    check_accuracy("cbrt", [](double x) { return dm::cbrt(x); }, ref_cbrt, {1e-300, 1e300, true, true}, 1.0);
    check_accuracy("cbrt", [](double x) { return dm::cbrt(x); }, ref_cbrt, {4.9e-324, 1e-300, true, true}, 1.0);
    check_accuracy("cbrt", [](double x) { return dm::cbrt(x); }, ref_cbrt, {-8.0, 8.0, false}, 1.0);
}

TEST_CASE("det_math: special cases are exact") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    CHECK(dm::exp(0.0) == 1.0);
    CHECK(dm::exp(-0.0) == 1.0);
    CHECK(dm::exp(710.0) == kInf);
    CHECK(dm::exp(kInf) == kInf);
    CHECK(dm::exp(-746.0) == 0.0);
    CHECK(dm::exp(-kInf) == 0.0);
    CHECK(dm::exp(709.78) < kInf);
    CHECK(dm::exp(-745.0) > 0.0);  // subnormal, not flushed
    CHECK(std::isnan(dm::exp(nan)));
    CHECK(dm::expm1(0.0) == 0.0);
    CHECK(std::signbit(dm::expm1(-0.0)));
    CHECK(dm::expm1(1e-300) == 1e-300);
    CHECK(dm::expm1(-50.0) == -1.0);
    CHECK(dm::expm1(-kInf) == -1.0);
    CHECK(dm::expm1(710.0) == kInf);
    CHECK(dm::log(1.0) == 0.0);
    CHECK(dm::log(0.0) == -kInf);
    CHECK(std::isnan(dm::log(-1.0)));
    CHECK(dm::log(kInf) == kInf);
    CHECK(std::isfinite(dm::log(4.9e-324)));
    CHECK(dm::pow(3.7, 1.0) == 3.7);
    CHECK(dm::pow(3.7, 0.0) == 1.0);
    CHECK(dm::pow(1.0, 123.4) == 1.0);
    CHECK(dm::pow(0.0, 0.687) == 0.0);
    CHECK(dm::pow(2.0, 10.0) == 1024.0);
    CHECK(dm::pow(9.0, 0.5) == 3.0);
    CHECK(dm::pow(-2.0, 3.0) == -8.0);
    CHECK(std::isnan(dm::pow(-2.0, 0.5)));
    CHECK(dm::pow(10.0, 400.0) == kInf);
    CHECK(dm::pow(10.0, -400.0) == 0.0);
    CHECK(dm::pow(kInf, 0.687) == kInf);
    CHECK(dm::sin(0.0) == 0.0);
    CHECK(std::signbit(dm::sin(-0.0)));
    CHECK(dm::cos(0.0) == 1.0);
    CHECK(dm::sin(1e-300) == 1e-300);
    CHECK(dm::cos(1e-300) == 1.0);
    CHECK(std::isnan(dm::sin(kInf)));
    CHECK(std::isnan(dm::cos(nan)));
    for (const double x : {1e22, 1.7e308, -3e150}) {  // Payne-Hanek: finite, in [-1, 1]
        CHECK(std::abs(dm::sin(x)) <= 1.0);
        CHECK(std::abs(dm::cos(x)) <= 1.0);
    }
    CHECK(dm::acos(1.0) == 0.0);
    CHECK(dm::acos(-1.0) == 3.141592653589793);
    CHECK(dm::acos(0.0) == 1.5707963267948966);
    CHECK(std::isnan(dm::acos(1.0000000000000002)));
    for (const double c : {1.0, 2.0, 3.0, 0.5, 10.0, 0x1p-300, 12345.0, 1024.0}) {  // exact cubes
        CHECK(dm::cbrt(c * c * c) == c);
        CHECK(dm::cbrt(-(c * c * c)) == -c);
    }
    CHECK(dm::cbrt(0.0) == 0.0);
    CHECK(std::signbit(dm::cbrt(-0.0)));
    CHECK(dm::cbrt(kInf) == kInf);
    CHECK(dm::cbrt(-kInf) == -kInf);
}
