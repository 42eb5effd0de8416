// The studies' statistics against closed forms.
#include "studies/statistics.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>

using namespace pb::studies;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

TEST_CASE("summarize: mean, sample sd, se, min, max of a known set; non-finite values skipped") {
    // 2 4 4 4 5 5 7 9: mean 5, sum of squares 32, sample sd sqrt(32/7)
    const Summary s = summarize({2, 4, kNaN, 4, 4, 5, 5, 7, std::numeric_limits<double>::infinity(), 9});
    CHECK(s.n == 8);
    CHECK(s.mean == 5.0);
    CHECK(s.sd == doctest::Approx(std::sqrt(32.0 / 7.0)).epsilon(1e-15));
    CHECK(s.se == doctest::Approx(std::sqrt(32.0 / 7.0) / std::sqrt(8.0)).epsilon(1e-15));
    CHECK(s.min == 2.0);
    CHECK(s.max == 9.0);

    const Summary one = summarize({3.5});
    CHECK(one.n == 1);
    CHECK(one.mean == 3.5);
    CHECK(std::isnan(one.sd));
    CHECK(std::isnan(one.se));
    const Summary none = summarize({kNaN});
    CHECK(none.n == 0);
    CHECK(std::isnan(none.mean));
    CHECK(std::isnan(none.min));
}

TEST_CASE("mean_curve: on the longest series' times, while at least half the series last") {
    // three runs ending at t = 4, 2 and 1: at least 2 of 3 are needed
    const Series a{{0, 1, 2, 3, 4}, {1.0, 0.8, 0.6, 0.4, 0.2}};
    const Series b{{0, 1, 2}, {1.0, 0.6, 0.2}};
    const Series c{{0, 1}, {1.0, 0.4}};
    const MeanCurve m = mean_curve({c, a, Series{}, b});
    REQUIRE(m.t.size() == 3);  // t = 3 has only one run left
    CHECK(m.t[2] == 2.0);
    CHECK(m.mean[0] == 1.0);
    CHECK(m.lo[0] == 1.0);  // no scatter
    CHECK(m.mean[1] == doctest::Approx(0.6));
    const double sd1 = std::sqrt((0.04 + 0.0 + 0.04) / 2.0);
    CHECK(m.hi[1] == doctest::Approx(0.6 + sd1));
    CHECK(m.lo[1] == doctest::Approx(0.6 - sd1));
    CHECK(m.mean[2] == doctest::Approx(0.4));  // a and b
    // a single series: its own curve, zero band
    const MeanCurve single = mean_curve({a});
    CHECK(single.t.size() == 5);
    CHECK(single.hi[4] == single.mean[4]);
    // a series sampled at other times does not count there
    const MeanCurve shifted = mean_curve({a, Series{{0, 1.5}, {1.0, 0.0}}});
    CHECK(shifted.mean[1] == 0.8);
    CHECK(mean_curve({}).t.empty());
    // held at their last values, the ended runs count to the end of the longest: no jump where one ends
    const MeanCurve held = mean_curve({c, a, b}, true);
    REQUIRE(held.t.size() == 5);
    CHECK(held.mean[2] == doctest::Approx((0.4 + 0.6 + 0.2) / 3));  // c held at 0.4
    CHECK(held.mean[4] == doctest::Approx((0.4 + 0.2 + 0.2) / 3));  // c at 0.4, b at 0.2
    // a last row between the grid's times (where a run stopped) is held from the next grid time
    const Series stopped{{0, 1, 1.4}, {1.0, 0.5, 0.2}};
    const MeanCurve off_grid = mean_curve({a, stopped}, true);
    REQUIRE(off_grid.t.size() == 5);
    CHECK(off_grid.mean[2] == doctest::Approx((0.6 + 0.2) / 2));
}

TEST_CASE("interpolate: linear inside, NaN outside") {
    const std::vector<double> t{0, 1, 3}, y{0, 10, 30};
    CHECK(interpolate(t, y, 0.5) == 5.0);
    CHECK(interpolate(t, y, 2.0) == 20.0);
    CHECK(interpolate(t, y, 3.0) == 30.0);
    CHECK(std::isnan(interpolate(t, y, 3.1)));
    CHECK(std::isnan(interpolate({}, {}, 0.0)));
}

TEST_CASE("richardson: exact for an O(h) and an O(h^2) sequence of the matching order") {
    auto first = [](double h) { return 2.0 + 3.0 * h; };
    auto second = [](double h) { return -1.0 + 5.0 * h * h; };
    for (double ratio : {2.0, 4.0}) {
        CAPTURE(ratio);
        const double h = 0.1;
        CHECK(richardson(first(h), first(h / ratio), ratio) == doctest::Approx(2.0).epsilon(1e-13));
        CHECK(richardson(second(h), second(h / ratio), ratio, 2.0) == doctest::Approx(-1.0).epsilon(1e-13));
        // the wrong order leaves an error
        CHECK(std::abs(richardson(second(h), second(h / ratio), ratio, 1.0) + 1.0) > 1e-3);
    }
}

TEST_CASE("pareto_front: by cost, each strictly more accurate than everything cheaper") {
    //                             0    1    2    3     4    5
    const std::vector<double> cost{1.0, 2.0, 3.0, 2.0, kNaN, 0.5};
    const std::vector<double> err{0.5, 0.3, 0.3, 0.6, 0.01, kNaN};
    CHECK(pareto_front(cost, err) == std::vector<std::size_t>{0, 1});
    CHECK(pareto_front({3, 2, 1}, {0.1, 0.2, 0.3}) == std::vector<std::size_t>{2, 1, 0});
    CHECK(pareto_front({1, 1}, {0.2, 0.1}) == std::vector<std::size_t>{1});
    CHECK(pareto_front({}, {}).empty());
}
