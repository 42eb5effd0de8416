// What the window measures live (physics.md 11.2): kT and the pressure in the
// panel, the speed histogram against the 2D Maxwell-Boltzmann curve, a coarse
// field over the box and velocity arrows.
#include "gui_app.hpp"
#include "gui_widgets.hpp"

#include "core/metrics.hpp"
#include "core/run_loop.hpp"
#include "render/colormap.hpp"
#include "render/overlay.hpp"
#include "render/plot.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>

namespace pb::gui {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr ImU32 kMaxwellColor = IM_COL32(214, 39, 40, 255);  // red: no other curve of a gas scene has it
const char* kFieldNames[] = {"off", "number density", "speed", "kT"};  // FieldKind order
const char* kFieldLabels[] = {"off", "density", "speed", "kT"};  // the radio buttons
const char* kFieldUnits[] = {"", "1/m2", "m/s", "J"};
// The pressure is the mean over this much real time (the impulses of every
// step in it: physics.md 11.2).
constexpr double kPressureWindow = 0.5;  // s
// Each frame the field keeps this much of its old sums: an average over the
// last ~10 frames, enough to calm a cell of a few particles.
constexpr double kFieldKeep = 0.9;

// Trails: about this many particles, each over this many frames.
constexpr int kTrailCount = 150;
constexpr int kTrailLength = 120;

// Hard-disk compressibility Z = PA/(N kT) of an elastic gas at area fraction phi (Henderson 1975).
double henderson_z(double phi) { return (1.0 + phi * phi / 8.0) / ((1.0 - phi) * (1.0 - phi)); }

}  // namespace

void GuiApp::update_measurements() {
    const State& s = sim_->state();
    kT_ = granular_temperature(s);
    // for the test: what the last frame showed
    if (log_.enabled() && frame_ % 30 == 0)
        log_.event("measure", "\"kT\":" + json_short(kT_) + ",\"pressure\":" + json_short(pressure_) +
                                  ",\"histogram\":" + (hist_drawn_ ? "true" : "false") +
                                  ",\"field\":" + json_string(kFieldNames[field_kind_]) +
                                  ",\"field_top\":" + json_short(field_kind_ != 0 ? field_top_ : NAN) +
                                  ",\"field_mean\":" + json_short(field_kind_ != 0 ? field_mean_ : NAN) +
                                  ",\"arrows\":" + (show_arrows_ ? "true" : "false") +
                                  ",\"trails\":" + std::to_string(trails_.size()));
    hist_drawn_ = false;
    // the pressure from core's [measure] (the window switches it on): the
    // impulses since the last interval, then a new interval
    if (sim_->scene().measure.pressure) {
        const auto now = Clock::now();
        const double span = s.time - sim_->counters().interval_start;
        if (std::chrono::duration<double>(now - last_pressure_).count() >= kPressureWindow && span > 0) {
            const Sample sample = take_sample(*sim_, tracker_);
            pressure_ = sample.pressure;
            wall_pressure_ = sample.wall_pressure;
            sim_->reset_interval();
            last_pressure_ = now;
        }
    } else {
        pressure_ = NAN;
        wall_pressure_.clear();
    }
    // the field, averaged over frames in which the state moved
    if (field_kind_ != 0) {
        const BoxParams& box = sim_->scene().box;
        const bool wide = box.width >= box.height;
        const int nx = wide ? field_cells_ : std::max(1, static_cast<int>(std::lround(field_cells_ * box.width / box.height)));
        const int ny = wide ? std::max(1, static_cast<int>(std::lround(field_cells_ * box.height / box.width))) : field_cells_;
        if (field_.nx() != nx || field_.ny() != ny || field_t_ < 0) {
            field_.reset(nx, ny, box.width, box.height);
            field_t_ = -1.0;
        }
        if (s.time != field_t_) {
            field_.accumulate(s, field_t_ < 0 ? 0.0 : kFieldKeep);
            field_t_ = s.time;
        }
    }
}

void GuiApp::build_measurements() {
    // the controls: two lines above the plots (histogram on the first, beside "plots")
    ImGui::SameLine();
    if (ImGui::Checkbox("histogram", &show_histogram_)) log_.set_bool("view.histogram", show_histogram_);
    log_widget("view.histogram");
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("the distribution of |v - u| against the 2D Maxwell-Boltzmann curve at the measured kT");
    ImGui::TextUnformatted("field");
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("a coarse field over the box, binned from particle centres and averaged over about "
                          "10 frames (noisy where a cell holds few particles)");
    for (int k = 0; k < 4; ++k) {
        ImGui::SameLine();
        if (ImGui::RadioButton(kFieldLabels[k], field_kind_ == k) && field_kind_ != k) {
            field_kind_ = k;
            field_t_ = -1.0;
            log_.set("view.field", kFieldNames[field_kind_]);
        }
        log_widget((std::string("view.field.") + kFieldLabels[k]).c_str());
    }
    if (ImGui::Checkbox("velocity arrows", &show_arrows_)) log_.set_bool("view.arrows", show_arrows_);
    log_widget("view.arrows");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("at most about 3000 (every k-th particle)");
    ImGui::SameLine();
    if (ImGui::Checkbox("trails", &show_trails_)) {
        log_.set_bool("view.trails", show_trails_);
        trails_.clear();
        trail_t_ = -1.0;
    }
    log_widget("view.trails");
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("the paths of about %d particles over the last %d frames that moved, fading with age",
                          kTrailCount, kTrailLength);
    if (field_kind_ != 0) {
        ImGui::SameLine();
        ImGui::SetNextItemWidth(ImGui::GetFontSize() * 8.0f);
        if (slider_int("cells", &field_cells_, 4, 64, false)) {
            field_t_ = -1.0;
            log_.set("view.field_cells", field_cells_);
        }
        log_widget("view.field_cells");
    }

    // the values: kT from the state, P from core's [measure] over the last half second
    const State& s = sim_->state();
    const double area = sim_->scene().box.width * sim_->scene().box.height;
    std::string line = "kT = " + num(kT_, "%.4g") + " J";
    if (!sim_->scene().measure.pressure) line += "   P: off";
    else if (std::isnan(pressure_)) line += "   P: measuring";
    else {
        line += "   P = " + num(pressure_, "%.4g") + " N/m";
        if (kT_ > 0 && s.size() > 0) {
            double disks = 0.0;
            for (double r : s.radius) disks += kPi * r * r;
            const double phi = disks / area;
            line += "\nZ = PA/(N kT) = " + num(pressure_ * area / (s.size() * kT_), "%.3g");
            if (phi < 0.7) line += " (elastic hard disks: " + num(henderson_z(phi), "%.3g") + ")";
        }
    }
    ImGui::TextWrapped("%s", line.c_str());
    log_widget("measure.values");
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("kT: fluctuation kinetic energy per particle, (1/N) sum 1/2 m |v - u|^2; P: virial "
                          "pressure over the last half second, kinetic term plus the impulses of the impacts "
                          "(physics.md 11.2); Z against Henderson's hard-disk equation of state");
    if (field_kind_ != 0) {
        // the field's scale in words too (the colour bar beside the box shows it, except in flat colour)
        const render::ColorRange r = field_color_range();
        ImGui::TextColored(kDimColor, "field: %s, 0 to %.3g %s (viridis, %d x %d cells)", r.label.c_str(), r.hi,
                           r.unit.c_str(), field_.nx(), field_.ny());
    }
    if (wall_pressure_.size() >= 4) {
        ImGui::PushStyleColor(ImGuiCol_Text, kDimColor);
        ImGui::TextWrapped("on the walls: left %.3g, right %.3g, floor %.3g, ceiling %.3g N/m", wall_pressure_[0],
                           wall_pressure_[1], wall_pressure_[2], wall_pressure_[3]);
        ImGui::PopStyleColor();
    }
}

void GuiApp::draw_speed_histogram(ImDrawList* dl, const render::PixelRect& rect, float font_px) {
    const State& s = sim_->state();
    // the range: a nice number above nearly all speeds, changed only when
    // the speeds outgrow it or fall well inside it (a steady axis)
    // (of the peculiar speeds: a bed shaken as a whole has a narrow distribution)
    const Vec2 u = centre_of_mass_velocity(s);
    std::vector<double> speeds;
    speeds.reserve(s.size());
    for (const auto& v : s.velocity) speeds.push_back((v - u).norm());
    const double target = render::round_up_nice(1.25 * render::robust_top(speeds, 0.99));
    if (target > 0 && (target > hist_vmax_ || target < 0.4 * hist_vmax_)) hist_vmax_ = target;
    const double v_max = hist_vmax_ > 0 ? hist_vmax_ : 1.0;
    const int bins = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(s.size()))), 8, 50);
    const SpeedHistogram h = speed_histogram(s, bins, v_max);
    const MaxwellCurve mb = maxwell_curve(s, h.kT);

    render::PlotSpec spec;
    spec.title = "speed distribution";
    spec.x = {"|v - u| (m/s)", false, 0.0, v_max};
    spec.y = {"p(v) (s/m)", false, 0.0, NAN};
    render::PlotCurve bars;
    bars.name = "measured";
    for (int k = 0; k < bins; ++k) {  // a staircase through the bins
        bars.x.push_back(h.edges[k]);
        bars.y.push_back(h.density[k]);
        bars.x.push_back(h.edges[k + 1]);
        bars.y.push_back(h.density[k]);
    }
    bars.thickness = 1.5f;
    render::PlotCurve curve;
    curve.name = mb.mass.size() > 1 ? "Maxwell-Boltzmann, mixture at kT" : "Maxwell-Boltzmann at kT";
    curve.color = kMaxwellColor;
    constexpr int kPoints = 80;
    for (int k = 0; k <= kPoints; ++k) {
        const double v = v_max * k / kPoints;
        curve.x.push_back(v);
        curve.y.push_back(mb(v));
    }
    spec.curves = {std::move(bars), std::move(curve)};
    render::draw_plot(dl, rect, spec, font_px);
    hist_drawn_ = true;
    widget_rects_.emplace_back("plot.histogram", Rect{rect.x0, rect.y0, rect.x1, rect.y1});
}

void GuiApp::build_field_overlay(ImDrawList* dl) {
    if (field_kind_ == 0 || field_.nx() == 0) return;
    const FieldKind kind = static_cast<FieldKind>(field_kind_);
    const Rect& B = layout_.box;
    const float inv = 1.0f / fb_scale_;
    std::vector<double> values;
    values.reserve(static_cast<std::size_t>(field_.nx()) * field_.ny());
    for (int j = 0; j < field_.ny(); ++j)
        for (int i = 0; i < field_.nx(); ++i) {
            const double v = field_.value(kind, i, j);
            if (std::isfinite(v)) values.push_back(v);
        }
    double top = render::robust_top(values, 0.98);
    if (!(top > 0)) top = 1.0;
    field_top_ = top;
    double sum = 0.0;
    for (double v : values) sum += v;
    field_mean_ = values.empty() ? NAN : sum / values.size();
    const double cw = sim_->scene().box.width / field_.nx(), ch = sim_->scene().box.height / field_.ny();
    for (int j = 0; j < field_.ny(); ++j)
        for (int i = 0; i < field_.nx(); ++i) {
            const double v = field_.value(kind, i, j);
            if (!std::isfinite(v)) continue;
            const render::Rgb c = render::colormap(render::Colormap::Viridis, v / top);
            const Vec2 a = view_.to_pixel(Vec2(i * cw, (j + 1) * ch)), b = view_.to_pixel(Vec2((i + 1) * cw, j * ch));
            dl->AddRectFilled(ImVec2(B.x0 + static_cast<float>(a.x()) * inv, B.y0 + static_cast<float>(a.y()) * inv),
                              ImVec2(B.x0 + static_cast<float>(b.x()) * inv, B.y0 + static_cast<float>(b.y()) * inv),
                              ImGui::GetColorU32(ImVec4(c.r, c.g, c.b, 0.62f)));
        }
}

void GuiApp::update_trails() {
    const State& s = sim_->state();
    if (!show_trails_ || s.size() == 0) {
        trails_.clear();
        return;
    }
    if (trail_t_ >= 0 && s.time == trail_t_) return;  // paused: nothing new
    if (s.time < trail_t_) trails_.clear();              // reset or a new scene
    if (trails_.empty()) trail_stride_ = std::max<std::int32_t>(1, static_cast<std::int32_t>(s.size() / kTrailCount));
    trail_t_ = s.time;
    std::map<std::int32_t, std::deque<Vec2>> kept;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s.id[i] % trail_stride_ != 0) continue;
        auto old = trails_.find(s.id[i]);
        std::deque<Vec2> path = old != trails_.end() ? std::move(old->second) : std::deque<Vec2>();
        path.push_back(s.position[i]);
        if (static_cast<int>(path.size()) > kTrailLength) path.pop_front();
        kept.emplace(s.id[i], std::move(path));
    }
    trails_ = std::move(kept);  // the particles that left take their trails with them
}

void GuiApp::build_trails(ImDrawList* dl) {
    if (!show_trails_) return;
    const Rect& B = layout_.box;
    const float inv = 1.0f / fb_scale_;
    const BoxParams& box = sim_->scene().box;
    for (const auto& [id, path] : trails_) {
        const std::size_t n = path.size();
        for (std::size_t k = 1; k < n; ++k) {
            const Vec2 d = path[k] - path[k - 1];
            // through a periodic side (or an outlet back to an inlet): no line across the box
            if (std::abs(d.x()) > 0.5 * box.width || std::abs(d.y()) > 0.5 * box.height) continue;
            const Vec2 a = view_.to_pixel(path[k - 1]), b = view_.to_pixel(path[k]);
            // the newer half opaque, the older half fading out
            const double age = double(n - 1 - k) / kTrailLength;
            const int alpha = age < 0.5 ? 255 : static_cast<int>(255 * 2.0 * (1.0 - age));
            dl->AddLine(ImVec2(B.x0 + static_cast<float>(a.x()) * inv, B.y0 + static_cast<float>(a.y()) * inv),
                        ImVec2(B.x0 + static_cast<float>(b.x()) * inv, B.y0 + static_cast<float>(b.y()) * inv),
                        IM_COL32(255, 255, 255, std::clamp(alpha, 0, 255)), 1.5f);
        }
    }
}

render::ColorRange GuiApp::field_color_range() const {
    render::ColorRange r;
    r.lo = 0.0;
    r.hi = field_top_ > 0 ? field_top_ : 1.0;
    r.map = render::Colormap::Viridis;
    r.label = kFieldNames[std::clamp(field_kind_, 0, 3)];
    r.unit = kFieldUnits[std::clamp(field_kind_, 0, 3)];
    return r;
}

void GuiApp::build_velocity_arrows(ImDrawList* dl) {
    if (!show_arrows_) return;
    const State& s = sim_->state();
    if (s.size() == 0) return;
    const Rect& B = layout_.box;
    const float inv = 1.0f / fb_scale_;
    // at most ~3000 arrows (every k-th particle): more only hide each other
    const std::size_t every = std::max<std::size_t>(1, s.size() / 3000);
    std::vector<double> speeds;
    speeds.reserve(s.size() / every + 1);
    double r_sum = 0.0;
    for (std::size_t i = 0; i < s.size(); i += every) {
        speeds.push_back(s.velocity[i].norm());
        r_sum += s.radius[i];
    }
    const double v_ref = render::robust_top(speeds, 0.98);
    if (!(v_ref > 0)) return;
    // the typical fast particle's arrow: three radii, 8 to 40 px
    const double r_px = view_.to_pixels(r_sum / speeds.size()) * inv;
    const double len_px = std::clamp(3.0 * r_px, 8.0, 40.0);
    const ImU32 col = IM_COL32(255, 255, 255, 255);
    for (std::size_t i = 0; i < s.size(); i += every) {
        const Vec2 p = view_.to_pixel(s.position[i]);
        const Vec2 v = s.velocity[i];
        const double l = len_px * std::min(v.norm() / v_ref, 1.5);
        if (l < 1.0) continue;
        const Vec2 d(v.x() / v.norm(), -v.y() / v.norm());  // y down on screen
        const ImVec2 a(B.x0 + static_cast<float>(p.x()) * inv, B.y0 + static_cast<float>(p.y()) * inv);
        const ImVec2 b(a.x + static_cast<float>(d.x() * l), a.y + static_cast<float>(d.y() * l));
        dl->AddLine(a, b, col, 1.2f);
        const float hx = static_cast<float>(d.x() * 0.3 * l), hy = static_cast<float>(d.y() * 0.3 * l);
        dl->AddLine(b, ImVec2(b.x - hx - 0.5f * hy, b.y - hy + 0.5f * hx), col, 1.2f);
        dl->AddLine(b, ImVec2(b.x - hx + 0.5f * hy, b.y - hy - 0.5f * hx), col, 1.2f);
    }
}

}  // namespace pb::gui
