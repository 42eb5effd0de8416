// What a frame of a run shows besides the particles: the colour scale that
// follows the run and the info panel. `particlebox run --frames/--video`
// (app/cli/export.cpp) and Simulation.render() of the Python module draw
// through these, so a frame looks the same from both.
#pragma once

#include "overlay.hpp"
#include "particle_renderer.hpp"

#include "core/scene.hpp"
#include "core/state.hpp"

#include <cmath>
#include <optional>
#include <string>

namespace pb::render {

// The colour scale of a run's frames. Automatic (no fixed range): its top is
// the 98th percentile of the current |v| (|omega| for spin), rising at once,
// falling with a 0.5 s (simulated) time constant but not below 1/20 of the
// largest so far, rounded up to a nice number (round_up_nice). A fixed range
// (lo < hi, both finite) is used as given.
class RunColorScale {
public:
    explicit RunColorScale(ColorMode mode = ColorMode::Speed, double range_lo = NAN, double range_hi = NAN)
        : mode_(mode), lo_(range_lo), hi_(range_hi) {}
    // The draw options for the state at simulated time t (updates the automatic scale).
    DrawOptions next(const State& state, double t);

private:
    ColorMode mode_;
    double lo_, hi_;
    double top_ = 0.0, peak_ = 0.0, t_ = 0.0;  // the automatic scale's state
};

// The names of the command line's --color and --overlay; empty for any other.
std::optional<ColorMode> color_mode_named(const std::string& name);      // flat | speed | spin | group
// Colouring by group: the legend's names, one per population of the scene.
void add_group_legend(const Scene& scene, const State& state, DrawOptions& draw);
std::optional<OverlayPlace> overlay_place_named(const std::string& name);  // auto | side | top | bottom | off

// The info panel of a run's frame: scene name, time, N, Ubar, e, f, fluid.
OverlayInfo run_overlay(const Scene& scene, const State& state, std::optional<double> ubar,
                        OverlayPlace place = OverlayPlace::Auto);

}  // namespace pb::render
