// The live plots, the status line and what is drawn over the box (colour
// bar, hover and drag marks).
#include "gui_app.hpp"
#include "gui_widgets.hpp"

#include "core/init.hpp"
#include "render/overlay.hpp"
#include "render/plot.hpp"
#include "render/wall_renderer.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>

namespace pb::gui {

void GuiApp::build_plots() {
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(6, 6));
    begin_fixed_window("Plots", layout_.plots, ImGuiWindowFlags_NoScrollbar);
    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 8);
    history_choice_ = std::clamp(history_choice_, 0, kHistoryCount - 1);
    if (ImGui::BeginCombo("history", kHistory[history_choice_].label)) {
        for (int i = 0; i < kHistoryCount; ++i)
            if (ImGui::Selectable(kHistory[i].label, i == history_choice_)) {
                history_choice_ = i;
                log_.set("view.history", kHistory[i].label);
            }
        ImGui::EndCombo();
    }
    log_widget("view.history");
    ImGui::SameLine();
    if (ImGui::Checkbox("plots", &show_plots_)) log_.set_bool("view.plots", show_plots_);
    log_widget("view.plots");
    build_measurements();
    ImGui::Spacing();

    const double now = sim_->state().time;
    const double span = kHistory[history_choice_].seconds;
    const double t_from = span > 0 ? std::max(0.0, now - span) : (history_.t.empty() ? 0.0 : history_.t.front());
    const std::size_t first = history_.first_at(t_from);
    auto slice = [&](const std::vector<double>& a) { return std::vector<double>(a.begin() + first, a.end()); };
    auto add_marks = [&](render::PlotSpec& spec) {
        for (const auto& m : history_.marks)
            if (m.t >= t_from) spec.markers.push_back({m.t, m.label, kChangeMark});
        if (tracker_.reached() && *tracker_.tau() >= t_from)
            spec.markers.push_back({*tracker_.tau(), tau_name() + " = " + num(*tracker_.tau(), "%.3g") + " s", 0});
    };
    // the axis grows with the run until the history length is reached
    const double x_max = std::max(now, t_from + 10 * sim_->scene().integrator.dt);

    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const float avail_w = ImGui::GetContentRegionAvail().x, avail_h = ImGui::GetContentRegionAvail().y;
    const float gap = 6.0f;
    const int plots = show_histogram_ ? 3 : 2;
    const float ph = std::floor((avail_h - gap * (plots - 1)) / plots);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const float font_px = std::clamp(std::round(std::min(avail_w, ph) / 24.0f), 13.0f, 16.0f);
    {
        render::PlotSpec spec;
        spec.title = ubar_name() + "(t)   mean-speed ratio";
        spec.x = {"t (s)", false, t_from, x_max};
        spec.y = {ubar_name(), false, 0.0, NAN};
        render::PlotCurve c;
        c.name = ubar_name();
        c.x = slice(history_.t);
        c.y = slice(history_.ubar);
        spec.curves.push_back(std::move(c));
        spec.ref_lines.push_back({tracker_.threshold(), num(tracker_.threshold(), "%.2g"), 0});
        add_marks(spec);
        spec.legend = false;
        render::draw_plot(dl, {origin.x, origin.y, origin.x + avail_w, origin.y + ph}, spec, font_px);
    }
    {
        render::PlotSpec spec;
        spec.title = "kinetic energy";
        spec.x = {"t (s)", false, t_from, x_max};
        spec.y = {"energy (J)", false, 0.0, NAN};
        render::PlotCurve tr, rot;
        tr.name = "translational";
        tr.x = slice(history_.t);
        tr.y = slice(history_.ke_trans);
        rot.name = "rotational";
        rot.x = tr.x;
        rot.y = slice(history_.ke_rot);
        // the total, as energy.png draws it: kinetic, plus gravity's potential when there is gravity
        const bool gravity = sim_->scene().forces.gravity.squaredNorm() > 0;
        render::PlotCurve total;
        total.name = gravity ? "total (with potential)" : "total kinetic";
        total.x = tr.x;
        const std::vector<double> pe = slice(history_.pe);
        for (std::size_t k = 0; k < tr.y.size(); ++k) total.y.push_back(tr.y[k] + rot.y[k] + (gravity ? pe[k] : 0.0));
        total.dashed = true;
        if (gravity) {
            render::PlotCurve pot;
            pot.name = "potential";
            pot.x = tr.x;
            pot.y = pe;
            spec.y.min = NAN;  // a potential may be negative
            spec.curves = {std::move(tr), std::move(rot), std::move(pot), std::move(total)};
        } else {
            spec.curves = {std::move(tr), std::move(rot), std::move(total)};
        }
        spec.title = gravity ? "energy" : "kinetic energy";
        add_marks(spec);
        render::draw_plot(dl, {origin.x, origin.y + ph + gap, origin.x + avail_w, origin.y + 2 * ph + gap}, spec, font_px);
    }
    if (show_histogram_)
        draw_speed_histogram(dl, {origin.x, origin.y + 2 * (ph + gap), origin.x + avail_w, origin.y + 3 * ph + 2 * gap},
                             font_px);
    ImGui::Dummy(ImVec2(avail_w, plots * ph + (plots - 1) * gap));
    ImGui::End();
    ImGui::PopStyleVar();
}

void GuiApp::build_status() {
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(10, 5));
    ImGui::PushStyleVar(ImGuiStyleVar_ItemSpacing, ImVec2(8, 3));
    begin_fixed_window("Status", layout_.status, ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoInputs);
    const State& s = sim_->state();
    const auto& c = sim_->counters();
    const double u = mean_speed(s);
    const auto ub = tracker_.ubar(u);
    auto si = [](double v) {
        char buf[32];
        if (v >= 1e9) std::snprintf(buf, sizeof buf, "%.2f G", v / 1e9);
        else if (v >= 1e6) std::snprintf(buf, sizeof buf, "%.2f M", v / 1e6);
        else if (v >= 1e4) std::snprintf(buf, sizeof buf, "%.1f k", v / 1e3);
        else std::snprintf(buf, sizeof buf, "%.0f", v);
        return std::string(buf);
    };
    ImGui::Text("t = %.3f s   %s = %s   %s   N = %zu   %s steps/s   %s particle-steps/s   %s collisions/s   "
                "max overlap %.3g %%",
                s.time, ubar_name().c_str(), ub ? num(*ub, "%.3f").c_str() : "-",
                tracker_.reached() ? (tau_name() + " = " + num(*tracker_.tau(), "%.3g") + " s").c_str() : "",
                s.size(), si(steps_per_s_).c_str(), si(particle_steps_per_s_).c_str(),
                si(collisions_per_s_).c_str(), c.max_overlap * 100.0);
    const double fps = times_avg_.total > 0 ? 1.0 / times_avg_.total : 0.0;
    ImGui::TextColored(kDimColor, "frame %.1f ms (%.0f fps): sim %.1f, ui %.1f, draw %.1f, swap %.1f ms   %s",
                       times_avg_.total * 1e3, fps, times_avg_.sim * 1e3, times_avg_.ui * 1e3, times_avg_.draw * 1e3,
                       times_avg_.swap * 1e3,
                       fast_ ? ("as fast as possible: " + num(sim_per_real_, "%.3g") + " sim s / real s").c_str()
                             : ("speed " + num(speed_, "%.3g") + "x").c_str());
    ImGui::SameLine();
    if (paused_) {
        ImGui::TextColored(kWarnColor, "   PAUSED");
    } else if (behind_) {
        ImGui::TextColored(kErrorColor, "   behind: %s", real_time_text().c_str());
    }
    if (!notice_.empty() && Clock::now() < notice_until_) {
        ImGui::SameLine();
        ImGui::TextColored(kWarnColor, "   %s", notice_.c_str());
    }
    ImGui::End();
    ImGui::PopStyleVar(2);
}

void GuiApp::build_box_overlay() {
    ImDrawList* dl = ImGui::GetBackgroundDrawList();
    const Rect& B = layout_.box;
    const float inv = 1.0f / fb_scale_;
    // box-viewport pixels -> window points
    auto to_window = [&](const Vec2& px) { return ImVec2(B.x0 + static_cast<float>(px.x()) * inv, B.y0 + static_cast<float>(px.y()) * inv); };

    build_field_overlay(dl);
    build_velocity_arrows(dl);
    build_trails(dl);
    // the colour bar, in window points
    if (view_.has_color_bar) {
        render::BoxView v = view_;
        v.width = static_cast<int>(B.w());
        v.height = static_cast<int>(B.h());
        v.scale *= inv;
        v.left = B.x0 + v.left * inv;
        v.right = B.x0 + v.right * inv;
        v.top = B.y0 + v.top * inv;
        v.bottom = B.y0 + v.bottom * inv;
        v.bar_x0 = B.x0 + v.bar_x0 * inv;
        v.bar_x1 = B.x0 + v.bar_x1 * inv;
        v.bar_y0 = B.y0 + v.bar_y0 * inv;
        v.bar_y1 = B.y0 + v.bar_y1 * inv;
        v.wall_px *= inv;
        v.font_px = std::clamp(v.font_px * inv, 13.0f, 18.0f);
        // with a field on, the bar is the field's (it covers the particles' colours)
        render::draw_color_bar(dl, v, field_kind_ != 0 ? field_color_range()
                                                       : render::resolve_color_range(sim_->state(), draw_options()));
    }

    const State& s = sim_->state();
    const ImGuiIO& io = ImGui::GetIO();
    auto at = [&](const Vec2& m) { return to_window(view_.to_pixel(m)); };
    // shut outlets: not in the simulated scene, drawn dim and thin
    for (std::size_t i = 0; i < all_outlets_.size(); ++i)
        if (!outlet_open_[i])
            dl->AddLine(at(all_outlets_[i].a), at(all_outlets_[i].b), IM_COL32(150, 110, 70, 200), 1.5f);
    // the obstacle under the mouse or being dragged: outlined
    long hot = wall_drag_;
    if (hot < 0 && drag_id_ < 0 && !io.WantCaptureMouse && B.contains(mouse_x_, mouse_y_) &&
        particle_at(s, mouse_box(), 3.0 * fb_scale_ / view_.scale) < 0)
        hot = render::wall_at(sim_->scene(), s.time, mouse_box(), 3.0 * fb_scale_ / view_.scale);
    if (hot >= 0 && static_cast<std::size_t>(hot) < sim_->scene().walls.size()) {
        const WallParams& w = sim_->scene().walls[hot];
        const Vec2 d = wall_displacement(w, s.time);
        const std::size_t n = w.kind == WallShape::Segment ? std::min<std::size_t>(w.points.size(), 2) : w.points.size();
        const bool closed = w.kind == WallShape::Polygon && n >= 3;
        for (std::size_t i = 0; i + 1 < n + (closed ? 1 : 0); ++i)
            dl->AddLine(at(w.points[i] + d), at(w.points[(i + 1) % n] + d), IM_COL32(255, 210, 80, 230), 2.0f);
        if (wall_drag_ < 0) {
            ImGui::BeginTooltip();
            const char* kind = w.kind == WallShape::Segment ? "segment"
                               : w.kind == WallShape::Polyline ? "polyline" : "polygon";
            ImGui::Text("wall %ld: %s, %zu points", hot, kind, w.points.size());
            if (w.thickness > 0) ImGui::Text("thickness %.3g m", w.thickness);
            ImGui::TextColored(kDimColor, "drag to move it");
            ImGui::EndTooltip();
        }
    }
    if (drag_id_ >= 0) {
        const long i = index_of_id(s, drag_id_);
        if (i >= 0) {
            const ImVec2 c = to_window(view_.to_pixel(s.position[i]));
            const float r = static_cast<float>(view_.to_pixels(s.radius[i])) * inv;
            dl->AddLine(c, ImVec2(mouse_x_, mouse_y_), IM_COL32(255, 210, 80, 220), 2.0f);
            dl->AddCircle(c, r + 2.0f, IM_COL32(255, 210, 80, 255), 0, 2.0f);
        }
    } else if (!io.WantCaptureMouse && B.contains(mouse_x_, mouse_y_)) {
        const Vec2 p = view_.to_box(Vec2((mouse_x_ - B.x0) * fb_scale_, (mouse_y_ - B.y0) * fb_scale_));
        const long i = particle_at(s, p, 3.0 * fb_scale_ / view_.scale);
        if (i >= 0) {
            const ImVec2 c = to_window(view_.to_pixel(s.position[i]));
            const float r = static_cast<float>(view_.to_pixels(s.radius[i])) * inv;
            dl->AddCircle(c, r + 2.0f, IM_COL32(255, 255, 255, 230), 0, 1.5f);
            ImGui::BeginTooltip();
            ImGui::Text("particle %d", s.id[i]);
            ImGui::Text("speed %.4g m/s", s.velocity[i].norm());
            ImGui::Text("spin  %.4g rad/s", s.omega[i]);
            ImGui::TextColored(kDimColor, "r = %.3g m, m = %.3g kg", s.radius[i], s.mass[i]);
            ImGui::EndTooltip();
        }
    }
}

}  // namespace pb::gui
