#include "run_frame.hpp"

#include <algorithm>
#include <vector>

namespace pb::render {

DrawOptions RunColorScale::next(const State& state, double t) {
    DrawOptions draw;
    draw.color_mode = mode_;
    if (mode_ == ColorMode::Flat || mode_ == ColorMode::Group) return draw;
    if (std::isfinite(lo_)) {
        draw.range_lo = lo_;
        draw.range_hi = hi_;
        return draw;
    }
    std::vector<double> values;
    values.reserve(state.size());
    if (mode_ == ColorMode::Speed)
        for (const auto& v : state.velocity) values.push_back(v.norm());
    else
        for (double w : state.omega) values.push_back(std::abs(w));
    const double target = robust_top(values, 0.98);
    const double decayed = top_ * std::exp(-std::max(0.0, t - t_) / 0.5);
    top_ = std::max({target, decayed, peak_ / 20});
    peak_ = std::max(peak_, top_);
    t_ = t;
    double top = round_up_nice(top_);
    if (!(top > 0)) top = 1.0;  // all at rest
    if (mode_ == ColorMode::Speed) draw.speed_max = top;
    else draw.omega_max = top;
    return draw;
}

std::optional<ColorMode> color_mode_named(const std::string& name) {
    if (name == "flat") return ColorMode::Flat;
    if (name == "speed") return ColorMode::Speed;
    if (name == "spin") return ColorMode::Spin;
    if (name == "group") return ColorMode::Group;
    return std::nullopt;
}

void add_group_legend(const Scene& scene, const State& state, DrawOptions& draw) {
    if (draw.color_mode != ColorMode::Group) return;
    // the legend leaves out an empty [particles] population (a scene of groups only)
    std::vector<char> present(scene.population_count(), 0);
    for (std::int32_t g : state.group)
        if (g >= 0 && g < scene.population_count()) present[g] = 1;
    for (int g = 0; g < scene.population_count(); ++g)
        draw.group_names.push_back(g == 0 && !present[0] ? std::string() : scene.population_name(g));
}

std::optional<OverlayPlace> overlay_place_named(const std::string& name) {
    if (name == "auto") return OverlayPlace::Auto;
    if (name == "side") return OverlayPlace::Side;
    if (name == "top") return OverlayPlace::Top;
    if (name == "bottom") return OverlayPlace::Bottom;
    if (name == "off") return OverlayPlace::Off;
    return std::nullopt;
}

OverlayInfo run_overlay(const Scene& scene, const State& state, std::optional<double> ubar, OverlayPlace place) {
    OverlayInfo info;
    info.title = scene.name;
    info.time_s = state.time;
    info.particles = static_cast<long long>(state.size());
    info.ubar = ubar ? *ubar : NAN;
    info.restitution = scene.collision.restitution;
    info.friction = scene.collision.friction;
    info.fluid = scene.fluid.preset;
    info.place = place;
    return info;
}

}  // namespace pb::render
