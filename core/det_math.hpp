// The elementary functions of the simulation, the same bits on every
// platform (docs/web.md, "Bit for bit"). The C library's exp, sin, pow, ...
// differ between glibc (the native build) and musl (the WebAssembly build) in
// the last bit for a few per cent of arguments, and neither is correctly
// rounded everywhere. These are written with IEEE-754 basic operations only
// (+ - * /, sqrt, conversions between integers and doubles, and exact
// operations on the representation: reading and setting the exponent), in a
// fixed order, with no fused multiply-add (the build passes
// -ffp-contract=off), so g++ on x86-64 and clang for WebAssembly give
// identical results. Each is within about 1 ulp of the true value (measured
// maxima in tests/core/test_det_math.cpp and docs/architecture.md). The
// methods are in det_math.cpp; the tables and coefficients are computed by
// scripts/det-math-tables.
//
// Every function of core/ that can change a result calls these, never
// <cmath>'s transcendental functions (sqrt, floor, fmod, ... are exact IEEE
// operations and stay std::).
#pragma once

#include <cstddef>

namespace pb::dmath {

double exp(double x);
double expm1(double x);  // e^x - 1, accurate for small x
// exp(x) and expm1(x) together, sharing the argument reduction: em1 is
// expm1(x); e is exp(x), except for |x| <= 1/32 where it is 1 + expm1(x)
// (also within 1 ulp, one polynomial for both).
void exp_expm1(double x, double& e, double& em1);
double log(double x);
// x^y for x >= 0 (and x < 0 with an integer y); exp(y log x) with log x
// carried to about 2^-65 so that the result keeps its last bit.
double pow(double x, double y);
double sin(double x);
double cos(double x);
void sin_cos(double x, double& s, double& c);
// sin(2 pi t) and cos(2 pi t) of a phase t in turns, as a periodic field
// (a flow's cells) has it: the reduction is exact, so this is cheaper than
// sin_cos, within about 2e-16 of the true values (an ulp of 1, not of a
// small result) and exact at the quarter turns.
void sin_cos_turns(double t, double& s, double& c);
// the same for the n phases t[0..n): s[k], c[k] as sin_cos_turns(t[k]) gives
// them, bit for bit, two at a time (the points of a field, x and y phases)
void sin_cos_turns(const double* t, double* s, double* c, std::size_t n);
double acos(double x);
double cbrt(double x);

}  // namespace pb::dmath
