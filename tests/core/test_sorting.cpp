// The steppers' small sorts (core/sorting.hpp): the support pass's ordering
// of contacts by (height, index) and the bounded insertion sort must give
// exactly std::sort's sequence (the results depend on the order, bit for bit).

#include "core/sorting.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

using pb::KeyedIndex;

namespace {
std::vector<KeyedIndex> indexed(const std::vector<double>& keys) {
    std::vector<KeyedIndex> v(keys.size());
    for (std::size_t k = 0; k < keys.size(); ++k) v[k] = {keys[k], std::int32_t(k)};
    return v;
}

// the radix sort's sequence, checked against std::sort's, entry by entry
// (the keys compared by their bits: -0 and +0 must come where std::sort puts them)
void check_radix(const std::vector<double>& keys) {
    std::vector<KeyedIndex> v = indexed(keys), scratch;
    std::vector<std::uint32_t> counts;
    pb::sort_by_key(v, scratch, counts);
    std::vector<KeyedIndex> expected = indexed(keys);
    std::sort(expected.begin(), expected.end());
    REQUIRE(v.size() == expected.size());
    for (std::size_t k = 0; k < v.size(); ++k) {
        CHECK(v[k].second == expected[k].second);
        CHECK(std::signbit(v[k].first) == std::signbit(expected[k].first));
    }
}
}  // namespace

TEST_CASE("sorting: sort_by_key gives std::sort's sequence, radix-sorted or not") {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    SUBCASE("empty, single and short lists (std::sort)") {
        check_radix({});
        check_radix({0.5});
        std::vector<double> keys(255);
        for (double& h : keys) h = std::floor(8.0 * unit(rng)) * 0.1;
        check_radix(keys);
    }
    SUBCASE("the shortest radix-sorted list") {
        std::vector<double> keys(256);
        for (double& h : keys) h = std::floor(8.0 * unit(rng)) * 0.1;
        check_radix(keys);
    }
    SUBCASE("spread heights") {
        std::vector<double> keys(20000);
        for (double& h : keys) h = 0.1 + 0.5 * unit(rng);
        check_radix(keys);
    }
    SUBCASE("layers: heights in tight clusters, many exactly equal") {
        std::vector<double> keys(20000);
        for (double& h : keys) {
            const double layer = std::floor(50.0 * unit(rng));
            h = 0.005 + layer * 0.00866 + (unit(rng) < 0.5 ? 0.0 : 1e-7 * unit(rng));
        }
        check_radix(keys);
    }
    SUBCASE("negative, zero of both signs, tiny and huge keys") {
        std::vector<double> keys;
        for (int k = 0; k < 5000; ++k) {
            const double pick = unit(rng);
            keys.push_back(pick < 0.2   ? -0.0
                           : pick < 0.4 ? 0.0
                           : pick < 0.6 ? -unit(rng)
                           : pick < 0.7 ? std::numeric_limits<double>::denorm_min() * (unit(rng) < 0.5 ? -1 : 1)
                           : pick < 0.8 ? -1e300 * unit(rng)
                                        : 1e300 * unit(rng));
        }
        check_radix(keys);
    }
    SUBCASE("all equal: index order") {
        check_radix(std::vector<double>(3000, 0.25));
    }
}

TEST_CASE("sorting: the insertion sort finishes a nearly sorted list and gives up on a shuffled one") {
    std::mt19937_64 rng(11);
    std::vector<double> keys(5000);
    for (std::size_t k = 0; k < keys.size(); ++k) keys[k] = 1e-3 * double(k);
    std::vector<KeyedIndex> v = indexed(keys);
    // a few neighbours swapped: a handful of moves
    for (std::size_t k = 10; k + 1 < v.size(); k += 97) std::swap(v[k], v[k + 1]);
    std::vector<KeyedIndex> expected = indexed(keys);
    CHECK(pb::insertion_sort_within(v.data(), v.data() + v.size(), std::less<KeyedIndex>(), v.size()));
    CHECK(v == expected);

    std::shuffle(v.begin(), v.end(), rng);
    CHECK_FALSE(pb::insertion_sort_within(v.data(), v.data() + v.size(), std::less<KeyedIndex>(), v.size()));
    // what it leaves is still every entry once
    std::sort(v.begin(), v.end());
    CHECK(v == expected);

    // with no bound (as the pair search sorts a particle's partners) it sorts anything
    std::shuffle(v.begin(), v.end(), rng);
    CHECK(pb::insertion_sort_within(v.data(), v.data() + v.size(), std::less<KeyedIndex>()));
    CHECK(v == expected);
}
