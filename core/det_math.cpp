// The methods of det_math.hpp. Building blocks: the exact error of a sum
// (two_sum) and of a product (two_prod, Dekker's splitting into 26-bit
// halves, no FMA), so that reductions and reconstructions can carry a second
// double ("lo") where one rounding would lose the last bit. Integers and the
// bits of a double are used for exact steps only: rounding to an integer
// (adding and subtracting 1.5 * 2^52), reading the exponent, building a
// power of two. The tables and Taylor coefficients are in det_math_tables.inc
// (scripts/det-math-tables).
#include "det_math.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace pb::dmath {

namespace {

#include "det_math_tables.inc"

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRound = 0x1.8p52;  // (y + kRound) - kRound: y rounded to an integer, |y| < 2^51
constexpr std::uint64_t kMantissa = (std::uint64_t(1) << 52) - 1;

inline std::uint64_t bits_of(double x) {
    std::uint64_t u;
    std::memcpy(&u, &x, sizeof u);
    return u;
}
inline double from_bits(std::uint64_t u) {
    double x;
    std::memcpy(&x, &u, sizeof x);
    return x;
}
// 2^k for k in [-1022, 1023], exactly
inline double pow2(int k) { return from_bits(std::uint64_t(k + 1023) << 52); }

// s + e = a + b exactly (Knuth)
inline void two_sum(double a, double b, double& s, double& e) {
    s = a + b;
    const double bb = s - a;
    e = (a - (s - bb)) + (b - bb);
}
// Dekker: a = hi + lo, each with at most 26 significant bits (|a| < 2^996)
inline void split(double a, double& hi, double& lo) {
    const double c = 134217729.0 * a;  // 2^27 + 1
    hi = c - (c - a);
    lo = a - hi;
}
// p + e = a * b exactly (Dekker), no FMA
inline void two_prod(double a, double b, double& p, double& e) {
    p = a * b;
    double ah, al, bh, bl;
    split(a, ah, al);
    split(b, bh, bl);
    e = (((ah * bh - p) + ah * bl) + al * bh) + al * bl;
}

// y 2^k for y in about [0.99, 2.01): one rounding, also where the result is
// beyond the normal range (k = 1024 near the overflow threshold; subnormal
// results are rounded twice, within 1 ulp of the subnormal result)
inline double scale(double y, int k) {
    if (static_cast<unsigned>(k + 1021) <= 2044u) return y * pow2(k);  // k in [-1021, 1023]
    if (k > 1023) return (y * pow2(k - 1)) * 2.0;
    return (y * pow2(k + 64)) * 0x1p-64;
}

// ---- exp ------------------------------------------------------------------
// x = (128 k + j) ln2/128 + r, |r| <= ln2/256 (Cody-Waite: ln2/128 in two
// parts, m * the first exact), so e^x = 2^k 2^(j/128) e^r with 2^(j/128)
// from the table as hi + lo and e^r - 1 = r + r^2/2! + ... + r^5/5! (the
// first omitted term r^6/6! < 6e-19). Reconstruction T_hi + (T_lo + T_hi p):
// one final rounding, every other error below 2^-60 of the result.
constexpr double kExpMax = 0x1.62e42fefa39efp+9;  // 709.78..., the largest x with a finite e^x
constexpr double kExpMin = -746.0;                // below, e^x < 2^-1075 rounds to 0

struct ExpReduced {
    double th, tl, p;  // 2^(j/128) = th + tl, e^r - 1 = p
    int k;
};
inline ExpReduced reduce_exp(double x, double extra = 0.0) {
    const double mf = (x * k128ByLn2 + kRound) - kRound;
    const double r = ((x - mf * kLn2By128Hi) - mf * kLn2By128Lo) + extra;
    const long long m = static_cast<long long>(mf);
    const int j = static_cast<int>(m & 127);
    const double p = r + (r * r) * (kExpPoly[0] + r * (kExpPoly[1] + r * (kExpPoly[2] + r * kExpPoly[3])));
    return {kExpTable[j][0], kExpTable[j][1], p, static_cast<int>((m - j) / 128)};
}
inline double exp_of(const ExpReduced& e) { return scale(e.th + (e.tl + e.th * e.p), e.k); }

// expm1 for |x| <= 1/32: x + x^2 (1/2! + x (1/3! + ... x^8/10!)), the first
// omitted term x^11/11! below 2^-66 |x|
// (for |x| <= 2^-7, the drag's usual case, to x^7 only: x^8/8! < 2^-64 |x|),
// in Estrin's order: the terms' products are independent
inline double expm1_small(double x) {
    const double* c = kExpm1Poly;  // 1/2!, 1/3!, ...
    const double x2 = x * x, x4 = x2 * x2;
    if (std::abs(x) <= 0x1p-7)
        return x + x2 * (((c[0] + c[1] * x) + x2 * (c[2] + c[3] * x)) + x4 * (c[4] + c[5] * x));
    const double q = ((c[0] + c[1] * x) + x2 * (c[2] + c[3] * x)) +
                     x4 * (((c[4] + c[5] * x) + x2 * (c[6] + c[7] * x)) + x4 * c[8]);
    return x + x2 * q;
}
// expm1 from the table: 2^k th - 1 + 2^k (tl + th p), the first difference
// with its exact error (two_sum), |x| in [1/32, 40]
inline double expm1_of(const ExpReduced& e) {
    const double s = pow2(e.k);
    double h, err;
    two_sum(s * e.th, -1.0, h, err);
    return h + (err + s * (e.tl + e.th * e.p));
}
}  // namespace

double exp(double x) {
    if (!(x <= kExpMax)) return x != x ? x : kInf;
    if (!(x >= kExpMin)) return 0.0;
    return exp_of(reduce_exp(x));
}

double expm1(double x) {
    if (!(x <= kExpMax)) return x != x ? x : kInf;
    if (x == 0.0) return x;  // keeps -0
    if (std::abs(x) <= 0.03125) return expm1_small(x);
    if (x < -40.0) return -1.0;         // e^x < 2^-57: -1 is the nearest double
    if (x > 40.0) return exp(x);        // e^x > 2^57: the -1 is below half an ulp
    return expm1_of(reduce_exp(x));
}

void exp_expm1(double x, double& e, double& em1) {
    if (std::abs(x) <= 0.03125) {  // e = 1 + em1: one more rounding, within 0.51 ulp
        em1 = x == 0.0 ? x : expm1_small(x);
        e = 1.0 + em1;
        return;
    }
    if (!(x <= kExpMax) || x < -40.0 || x > 40.0) {
        e = exp(x);
        em1 = expm1(x);
        return;
    }
    const ExpReduced r = reduce_exp(x);
    e = exp_of(r);
    em1 = expm1_of(r);
}

// ---- log ------------------------------------------------------------------
// x = 2^e z with z in [0.70703125, 1.4140625) (the binade chosen by the top 7
// mantissa bits j, which also pick a table row); z c^-1 = 1 + r exactly, with
// c^-1 the row's reciprocal of the interval's centre (26 bits: z split into
// 27 + 26 bits gives exact products, and their sum is kept as r + rl), so
// log x = e ln2 + log c + log1p(r + rl), log1p(r) = r - r^2/2 + ... + r^9/9
// for |r| <= 2^-7 (first omitted term below 2^-70 r), rl (1 - r) for the
// rest. The sum is carried as hi + lo (error below 2^-68 of the result).
namespace {
// x = 2^e z (finite x > 0, z in [0.70703125, 1.41421875)), the table row j
// of x's top 7 mantissa bits, and the reduction's multiplier c^-1 with z
// split exactly into zh (its upper 27 bits) + zl: log's and pow's reduction.
// zh and zl are those of 2z from row 53 on (z below 1): with c^-1 halved
// there, the products zh c^-1 and zl c^-1 are the same numbers exactly (a
// factor of 2 changes no rounding), and z needs no choice of exponent, whose
// branch would be as good as random from one particle's drag to the next.
struct LogArgument {
    int e, j;
    double zh, zl, invc;
};
constexpr std::array<double, 128> halved_from_53(const double (&table)[128][3]) {
    std::array<double, 128> out{};
    for (int j = 0; j < 128; ++j) out[j] = j >= 53 ? 0.5 * table[j][0] : table[j][0];
    return out;
}
constexpr std::array<double, 128> kLogMultiplier = halved_from_53(kLogTable);
inline LogArgument log_argument(double x) {
    std::uint64_t ix = bits_of(x);
    int e = 0;
    if (ix < (std::uint64_t(1) << 52)) {  // subnormal
        ix = bits_of(x * 0x1p54);
        e = -54;
    }
    const std::uint64_t mant = ix & kMantissa;
    const int j = static_cast<int>(mant >> 45);
    e += static_cast<int>(ix >> 52) - 1023 + (j >= 53);
    const std::uint64_t zbits = mant | 0x3ff0000000000000ull;  // (2z from row 53 on)
    const double zh = from_bits(zbits & ~((std::uint64_t(1) << 26) - 1));
    return {e, j, zh, from_bits(zbits) - zh, kLogMultiplier[j]};
}

inline void log_dd(double x, double& hi, double& lo) {  // finite x > 0
    const auto [e, j, zh, zl, invc] = log_argument(x);
    double r, rl;
    two_sum(zh * invc - 1.0, zl * invc, r, rl);
    double q = kLogPoly[7];
    for (int i = 6; i >= 0; --i) q = kLogPoly[i] + r * q;
    const double poly = (r * r) * q;
    const double ef = static_cast<double>(e);
    double s1, e1, s2, e2;
    two_sum(ef * kLn2Hi, kLogTable[j][1], s1, e1);
    two_sum(s1, r, s2, e2);
    const double low = (e1 + e2) + (((ef * kLn2Lo + kLogTable[j][2]) + (rl - r * rl)) + poly);
    two_sum(s2, low, hi, lo);
}
}  // namespace

double log(double x) {
    if (!(x > 0.0)) return x == 0.0 ? -kInf : kNaN;
    if (!(x < kInf)) return x;
    double hi, lo;
    log_dd(x, hi, lo);
    return hi;
}

// ---- pow ------------------------------------------------------------------
// x^y = e^(y log x) with log x = A + B: A = e ln2 + log c, both parts rounded
// to multiples of 2^-16 (so A is exact with at most 26 bits), B the rest in
// one double, r = z c^-1 - 1 from exact products rounded once (|r| <= 2^-7,
// log1p to r^8): B's
// absolute error stays below 2^-60. y is split into 26 + 27 bits, so y_h A
// and y_l A are exact, and y log x = th + tl to about 2^-60; e^(th + tl) is
// exp's reduction of th with tl added to r. So the result has exp's final
// rounding and an error of about 2^-60 relative besides.
namespace {
inline void log_short(double x, double& A, double& B) {  // finite x > 0
    const auto [e, j, zh, zl, invc] = log_argument(x);
    const double r = (zh * invc - 1.0) + zl * invc;  // exact terms, one rounding
    const double r2 = r * r;
    const double* c = kLogPolyShort;  // r^2 (c0 + c1 r + ... + c6 r^6), in Estrin's order
    const double q = ((c[0] + c[1] * r) + r2 * (c[2] + c[3] * r)) + (r2 * r2) * ((c[4] + c[5] * r) + r2 * c[6]);
    const double ef = static_cast<double>(e);
    A = ef * kLn2Short + kLogShort[j][0];
    B = ((ef * kLn2Rest + kLogShort[j][1]) + r) + r2 * q;
}
// e^(y (A + B)): y split so that y_h A and y_l A are exact, the exponent
// carried as th + tl
inline double exp_of_product(double y, double A, double B) {
    double yh, yl;
    split(y, yh, yl);
    const double p1 = yh * A, p2 = yl * A + y * B;  // |p2| < |p1| unless A = 0, where p1 = 0
    const double th = p1 + p2, tl = p2 - (th - p1);
    if (!(th <= kExpMax)) return kInf;
    if (!(th >= kExpMin)) return 0.0;
    return exp_of(reduce_exp(th, tl));
}
}  // namespace

double pow(double x, double y) {
    // the usual case: x positive and normal, y finite, nonzero and below 2^900
    const std::uint64_t ix = bits_of(x), ay = bits_of(y) & ~(std::uint64_t(1) << 63);
    if (ix - 0x0010000000000000ull < 0x7fe0000000000000ull - 0x0010000000000000ull && ay - 1 < 0x7830000000000000ull - 1 &&
        x != 1.0) {
        double A, B;
        log_short(x, A, B);
        return exp_of_product(y, A, B);
    }
    if (y == 0.0 || x == 1.0) return 1.0;
    if (y == 1.0) return x;
    if (x != x || y != y) return kNaN;
    double sign = 1.0;
    if (x < 0.0 || (x == 0.0 && std::signbit(x))) {
        if (std::abs(y) < 0x1p53) {
            if (y != std::floor(y)) return kNaN;
            if (std::fmod(y, 2.0) != 0.0) sign = -1.0;
        }
        x = -x;
    }
    if (x == 0.0) return y > 0.0 ? sign * 0.0 : sign * kInf;
    if (x == kInf) return y > 0.0 ? sign * kInf : sign * 0.0;
    if (std::abs(y) == kInf) return (x < 1.0) == (y > 0.0) ? 0.0 : kInf;
    double A, B;
    log_short(x, A, B);
    const double t = y * (A + B);
    if (!(std::abs(t) < 1000.0)) return sign * (t > 0.0 ? kInf : 0.0);
    return sign * exp_of_product(y, A, B);
}

// ---- sin, cos ---------------------------------------------------------------
// x = n pi/2 + r with |r| <= pi/4, r carried as r + rl. Below |x| = 1.6e6
// (|n| < 2^20): Cody-Waite with pi/2 in four parts (33, 33, 33 and 53 bits;
// n times each of the first three exact; x - n p1 exact, its difference with
// n p2 with the exact error, n p3 + n p4 added to that error, r + rl renormalised).
// Above: Payne-Hanek, x's 53-bit mantissa times a 256-bit window of 2/pi's
// bits in integer arithmetic, the window chosen so that the bits dropped
// above it only add multiples of 4; the fraction (126 bits) times pi/2 in
// double-double. Then Taylor polynomials on [-pi/4, pi/4]: sin r to r^17,
// cos r to r^16 (first omitted terms 1.2e-19 and 2e-18 relative), with
// rl's first-order terms; cos takes r^2 exactly and 1 - r^2/2 with its
// rounding error, so each is one final rounding and small change.
namespace {
inline int reduce_large(double ax, double& r, double& rl) {  // finite ax >= 1.6e6
    using u128 = unsigned __int128;
    const std::uint64_t ix = bits_of(ax);
    const int E = static_cast<int>(ix >> 52) - 1075;  // ax = M 2^E
    const std::uint64_t M = (ix & kMantissa) | (std::uint64_t(1) << 52);
    // the words of 2/pi whose products with M have bits below 4: from k0
    const int num = E - 2;
    const int k0 = num >= 0 ? num / 64 : -((-num + 63) / 64);
    const int s = E - 64 * k0;  // in [2, 65]
    auto word = [](int k) { return k < 0 ? std::uint64_t(0) : kTwoOverPiBits[k]; };
    std::uint64_t p[5];
    u128 t = u128(M) * word(k0 + 3);
    p[0] = std::uint64_t(t);
    t = u128(M) * word(k0 + 2) + (t >> 64);
    p[1] = std::uint64_t(t);
    t = u128(M) * word(k0 + 1) + (t >> 64);
    p[2] = std::uint64_t(t);
    t = u128(M) * word(k0) + (t >> 64);
    p[3] = std::uint64_t(t);
    p[4] = std::uint64_t(t >> 64);
    // x 2/pi = P 2^(s - 256): take bits [130 - s, 258 - s), (x 2/pi mod 4) 2^126
    const int sh = 130 - s, q = sh / 64, b = sh % 64;
    const std::uint64_t lo64 = b ? (p[q] >> b) | (p[q + 1] << (64 - b)) : p[q];
    const std::uint64_t hi64 = b ? (p[q + 1] >> b) | (p[q + 2] << (64 - b)) : p[q + 1];
    int n = static_cast<int>(hi64 >> 62);
    u128 f = ((u128(hi64) << 64) | lo64) & ((u128(1) << 126) - 1);
    double sign = 1.0;
    if (f >> 125) {  // fraction >= 1/2: the next quadrant, from below
        f = (u128(1) << 126) - f;
        n += 1;
        sign = -1.0;
    }
    if (f == 0) {
        r = rl = 0.0;
        return n & 3;
    }
    const std::uint64_t fh = std::uint64_t(f >> 64), fl = std::uint64_t(f);
    const int lz = fh ? __builtin_clzll(fh) : 64 + __builtin_clzll(fl);
    const u128 u = f << lz;  // top bit at 127; the fraction is u 2^(-126 - lz)
    // the top 53 bits exactly, the next 63 rounded once
    const double fa = static_cast<double>(std::uint64_t(u >> 75)) * pow2(75 - 126 - lz);
    const double fb =
        static_cast<double>(static_cast<std::int64_t>(std::uint64_t(u >> 12) & 0x7fffffffffffffffull)) *
        pow2(12 - 126 - lz);
    double ph, pl;
    two_prod(fa, kHalfPiHi, ph, pl);
    pl += fa * kHalfPiLo + fb * kHalfPiHi;
    two_sum(ph, pl, r, rl);
    r *= sign;
    rl *= sign;
    return n & 3;
}

// n mod 4 and r + rl with x = n pi/2 + r + rl
inline int reduce_half_pi(double x, double& r, double& rl) {
    const double ax = std::abs(x);
    if (ax <= 0x1.921fb54442d18p-1) {  // |x| <= pi/4
        r = x;
        rl = 0.0;
        return 0;
    }
    if (ax < 1.6e6) {
        const double nf = (x * kTwoOverPi + kRound) - kRound;
        double a, ea;
        two_sum(x - nf * kHalfPi1, -(nf * kHalfPi2), a, ea);
        const double tail = ea - (nf * kHalfPi3 + nf * kHalfPi4);
        r = a + tail;
        rl = tail - (r - a);
        return static_cast<int>(static_cast<long long>(nf) & 3);
    }
    const int n = reduce_large(ax, r, rl);
    if (x > 0.0) return n;
    r = -r;
    rl = -rl;
    return (4 - n) & 3;
}

inline double sin_kernel(double r, double rl) {
    const double r2 = r * r, r4 = r2 * r2;
    const double* c = kSinPoly;  // r^3 (c0 + c1 r^2 + ... + c7 r^14), Estrin's order
    const double q = ((c[0] + c[1] * r2) + r4 * (c[2] + c[3] * r2)) + (r4 * r4) * ((c[4] + c[5] * r2) + r4 * (c[6] + c[7] * r2));
    return r + (r * (r2 * q) + (rl - (0.5 * r2) * rl));
}

inline double cos_kernel(double r, double rl) {
    // r^2 = rh^2 + (r - rh)(r + rh) with rh = r's upper 26 bits: r^2/2 = hr + hl, hr exact
    double rh, rt;
    split(r, rh, rt);
    const double hr = 0.5 * (rh * rh), hl = 0.5 * (rt * (r + rh));
    const double w = 1.0 - hr;
    const double r2 = r * r, r4 = r2 * r2;
    const double* c = kCosPoly;  // r^4 (c0 + c1 r^2 + ... + c6 r^12), Estrin's order
    const double q = ((c[0] + c[1] * r2) + r4 * (c[2] + c[3] * r2)) + (r4 * r4) * ((c[4] + c[5] * r2) + r4 * c[6]);
    return w + (((1.0 - w) - hr) + (r4 * q - (hl + r * rl)));
}
}  // namespace

void sin_cos(double x, double& s, double& c) {
    if (!(std::abs(x) < kInf)) {
        s = c = x - x;  // NaN
        return;
    }
    double r, rl;
    const int n = reduce_half_pi(x, r, rl);
    const std::uint64_t sk = bits_of(sin_kernel(r, rl)), ck = bits_of(cos_kernel(r, rl));
    // the quadrant without branches (n is as good as random from one particle to the next):
    // odd n swaps sin and cos, n = 2, 3 negate sin, n = 1, 2 negate cos
    const std::uint64_t odd = std::uint64_t(0) - std::uint64_t(n & 1);
    const std::uint64_t sign_s = std::uint64_t(n & 2) << 62, sign_c = std::uint64_t((n + 1) & 2) << 62;
    s = x == 0.0 ? x : from_bits(((ck & odd) | (sk & ~odd)) ^ sign_s);
    c = from_bits(((sk & odd) | (ck & ~odd)) ^ sign_c);
}

// sin and cos of 2 pi t: t = j/64 + f exactly (64 t and its nearest integer
// are exact for |64 t| < 2^51, and so is their difference), theta = 2 pi f/64
// with |theta| <= pi/64, and the angle-sum formulas with sin, cos of
// 2 pi j/64 from the table: sin theta to theta^9, cos theta - 1 to theta^8
// (first omitted terms below 1e-21). Each result is the table entry plus a
// correction below 0.05, so the error is about an ulp of 1 (2.2e-16) at
// most, and the quarter turns are exact.
namespace {
// two phases side by side, one in each lane of a two-double vector: one
// instruction does both where the machine has such vectors, two where it has
// not (WebAssembly without SIMD); the same IEEE operations either way
typedef double Lanes __attribute__((vector_size(16)));
typedef long long LaneBits __attribute__((vector_size(16)));
// the table's entries for j = the nearest integer to u mod 64, from the low
// bits of u + kRound (as (long long)ju & 63 gives it)
inline void turn_entries(double shifted, double& S, double& C) {
    const auto j = static_cast<int>(bits_of(shifted) & 63);
    S = kTurnTable[j][0];
    C = kTurnTable[j][1];
}
inline void turn_entries(const Lanes& shifted, Lanes& S, Lanes& C) {
    LaneBits bits;
    std::memcpy(&bits, &shifted, sizeof bits);
    const LaneBits j = bits & 63;
    S = Lanes{kTurnTable[j[0]][0], kTurnTable[j[1]][0]};
    C = Lanes{kTurnTable[j[0]][1], kTurnTable[j[1]][1]};
}
// the method above for u = 64 t with |u| < 2^50, on one phase or two
template <class V>
inline void sin_cos_of_turns64(const V& u, V& s, V& c) {
    const V shifted = u + kRound;
    const V f = u - (shifted - kRound);
    V S, C;
    turn_entries(shifted, S, C);
    const V theta = f * kTwoPiBy64Hi + f * kTwoPiBy64Lo;
    const V t2 = theta * theta;
    const V sn = theta + theta * t2 * (kSinPoly[0] + t2 * (kSinPoly[1] + t2 * (kSinPoly[2] + t2 * kSinPoly[3])));
    const V cm1 = t2 * (-0.5 + t2 * (kCosPoly[0] + t2 * (kCosPoly[1] + t2 * kCosPoly[2])));
    s = S + (S * cm1 + C * sn);
    c = C + (C * cm1 - S * sn);
}
inline void sin_cos_turns_kernel(double t, double& s, double& c) {
    const double u = 64.0 * t;
    if (!(std::abs(u) < 0x1p50)) {  // huge, infinite or NaN: in radians (the phase has no fraction left)
        sin_cos(t * (64.0 * kTwoPiBy64Hi), s, c);
        return;
    }
    sin_cos_of_turns64(u, s, c);
}
}  // namespace

void sin_cos_turns(double t, double& s, double& c) { sin_cos_turns_kernel(t, s, c); }

void sin_cos_turns(const double* t, double* s, double* c, std::size_t n) {
    std::size_t i = 0;
    for (; i + 2 <= n; i += 2) {
        Lanes phase;
        std::memcpy(&phase, t + i, sizeof phase);
        const Lanes u = phase * 64.0;
        if (!(std::abs(u[0]) < 0x1p50 && std::abs(u[1]) < 0x1p50)) {
            sin_cos_turns_kernel(t[i], s[i], c[i]);
            sin_cos_turns_kernel(t[i + 1], s[i + 1], c[i + 1]);
            continue;
        }
        Lanes sines, cosines;
        sin_cos_of_turns64(u, sines, cosines);
        std::memcpy(s + i, &sines, sizeof sines);
        std::memcpy(c + i, &cosines, sizeof cosines);
    }
    if (i < n) sin_cos_turns_kernel(t[i], s[i], c[i]);
}

double sin(double x) {
    if (x == 0.0) return x;
    if (!(std::abs(x) < kInf)) return x - x;
    double r, rl;
    const int n = reduce_half_pi(x, r, rl);
    const double v = (n & 1) ? cos_kernel(r, rl) : sin_kernel(r, rl);
    return (n & 2) ? -v : v;
}

double cos(double x) {
    if (!(std::abs(x) < kInf)) return x - x;
    double r, rl;
    const int n = reduce_half_pi(x, r, rl);
    const double v = (n & 1) ? sin_kernel(r, rl) : cos_kernel(r, rl);
    return ((n + 1) & 2) ? -v : v;
}

// ---- acos -------------------------------------------------------------------
// |x| <= 1/2: pi/2 - asin x, asin x = x + x^3 (1/6 + 3/40 x^2 + ...), the
// Taylor series to x^55 (first omitted term below 2^-60 x at 1/2), pi/2 - x
// with its exact error. |x| > 1/2: acos |x| = 2 asin s, s = sqrt((1 - |x|)/2)
// <= 1/2, with sqrt's rounding error carried (s + sl) and added through
// d asin/ds = 1/sqrt(1 - s^2) ~ 1 + s^2/2 + 3 s^4/8; acos x = pi - acos |x|
// for x < 0.
namespace {
inline double asin_tail(double x, double x2) {  // asin x - x
    double q = kAsinPoly[26];
    for (int i = 25; i >= 0; --i) q = kAsinPoly[i] + x2 * q;
    return x * (x2 * q);
}
}  // namespace

double acos(double x) {
    const double ax = std::abs(x);
    if (!(ax <= 1.0)) return kNaN;
    if (ax <= 0.5) {
        double h, e;
        two_sum(kHalfPiHi, -x, h, e);
        return h + ((e + kHalfPiLo) - asin_tail(x, x * x));
    }
    if (ax == 1.0) return x > 0.0 ? 0.0 : kPiHi;
    const double w = (1.0 - ax) * 0.5;
    const double s = std::sqrt(w);
    double ss, sse;
    two_prod(s, s, ss, sse);
    const double sl = ((w - ss) - sse) / (2.0 * s);
    const double rest = asin_tail(s, ss) + sl * (1.0 + ss * (0.5 + 0.375 * ss));  // asin(s + sl) - s
    if (x > 0.0) return 2.0 * (s + rest);
    double h, e;
    two_sum(kPiHi, -2.0 * s, h, e);
    return h + ((e + kPiLo) - 2.0 * rest);
}

// ---- cbrt -------------------------------------------------------------------
// |x| = 2^(3q) c with c in [1, 8) (exact: exponent arithmetic); c^(1/3) from a
// quadratic on [1, 2), [2, 4) or [4, 8) (interpolating c^(1/3) at the three
// Chebyshev nodes, relative error below 9e-4), two Halley steps
// y (y^3 + 2c) / (2 y^3 + c) (cubic convergence: 1e-9, then the double's
// limit), and a last Newton step on the exact residual c - y^3 (y^3 by
// two_prod), so the result is y's rounding: cubes of doubles come out exact.
double cbrt(double x) {
    if (x == 0.0 || !(std::abs(x) < kInf)) return x + x;  // +-0, +-inf, NaN
    double ax = std::abs(x);
    int e = 0;
    if (ax < 0x1p-1022) {
        ax *= 0x1p54;
        e = -54;
    }
    const std::uint64_t ix = bits_of(ax);
    e += static_cast<int>(ix >> 52) - 1023;
    const int q = e >= 0 ? e / 3 : -((-e + 2) / 3);
    const int rem = e - 3 * q;
    const double m = from_bits((ix & kMantissa) | 0x3ff0000000000000ull);
    const double c = rem == 0 ? m : (rem == 1 ? 2.0 * m : 4.0 * m);
    static constexpr double kGuess[3][3] = {{0.625687, 0.433561, -0.0583617},
                                            {0.788317, 0.273126, -0.0183828},
                                            {0.993217, 0.172059, -0.00579022}};
    double y = kGuess[rem][0] + c * (kGuess[rem][1] + c * kGuess[rem][2]);
    for (int it = 0; it < 2; ++it) {
        const double y3 = y * y * y;
        y = y * (y3 + 2.0 * c) / (2.0 * y3 + c);
    }
    double a, al, b, bl;
    two_prod(y, y, a, al);
    two_prod(a, y, b, bl);
    const double d = (c - b) - (bl + al * y);
    y = y + d / (3.0 * (y * y));
    const double r = y * pow2(q);
    return x < 0.0 ? -r : r;
}

}  // namespace pb::dmath
