// A random-number source that gives the same sequence on every platform: the
// standard fixes mt19937_64's output, but not what std::uniform_real_distribution
// or std::normal_distribution make of it, so those are written out here.
#pragma once

#include "det_math.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

namespace pb {

class Rng {
public:
    explicit Rng(std::uint64_t seed) : engine_(seed) {}

    // Uniform in [0, 1), 53 random bits.
    double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

    // Standard normal (Box-Muller; the second value is kept for the next call).
    double normal() {
        if (has_spare_) {
            has_spare_ = false;
            return spare_;
        }
        double u1 = uniform();
        while (u1 <= 0.0) u1 = uniform();
        const double u2 = uniform();
        const double radius = std::sqrt(-2.0 * dmath::log(u1));
        const double angle = 6.283185307179586 * u2;
        double s, c;
        dmath::sin_cos(angle, s, c);
        spare_ = radius * s;
        has_spare_ = true;
        return radius * c;
    }

    std::mt19937_64& engine() { return engine_; }

    // The whole state as text (the engine's words, then the normal value kept
    // for the next call, bit for bit), for checkpoints: restore_state of it
    // continues the very same sequence.
    std::string save_state() const {
        std::uint64_t spare_bits = 0;
        std::memcpy(&spare_bits, &spare_, sizeof spare_bits);
        std::ostringstream out;
        out << engine_ << ' ' << (has_spare_ ? 1 : 0) << ' ' << spare_bits;
        return out.str();
    }
    // Throws std::invalid_argument (and keeps the old state) when the text is
    // not one that save_state wrote.
    void restore_state(const std::string& text) {
        std::istringstream in(text);
        std::mt19937_64 engine;
        int has_spare = -1;
        std::uint64_t spare_bits = 0;
        std::string rest;
        in >> engine >> has_spare >> spare_bits;
        if (in.fail() || (has_spare != 0 && has_spare != 1) || (in >> rest))
            throw std::invalid_argument("not a random-number state written by Rng::save_state");
        engine_ = engine;
        has_spare_ = has_spare == 1;
        std::memcpy(&spare_, &spare_bits, sizeof spare_);
    }

    bool operator==(const Rng& other) const {
        return engine_ == other.engine_ && has_spare_ == other.has_spare_ &&
               std::memcmp(&spare_, &other.spare_, sizeof spare_) == 0;
    }
    bool operator!=(const Rng& other) const { return !(*this == other); }

private:
    std::mt19937_64 engine_;
    double spare_ = 0.0;
    bool has_spare_ = false;
};

}  // namespace pb
