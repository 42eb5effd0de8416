// The frame loop: events -> physics (paced to real time, within a wall-time
// budget per frame) -> measurements -> the ImGui panel, plots and status -> the
// box drawn by ParticleRenderer into its rect -> ImGui drawn by
// ImGuiGlRenderer -> swap.
#include "gui_app.hpp"

#include "core/metrics.hpp"

#include <SDL.h>
#include <backends/imgui_impl_sdl.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <thread>

namespace pb::gui {

namespace {

// Physics wall time allowed per frame: what is left of kTargetFrame after the
// rest of the frame (panel, drawing, swap: their running averages), between
// kMinBudget (or a fifth of the rest) and kMaxBudget, spent as a credit
// (advance_simulation). Beyond it the loop drops what it owes and the panel
// says how far behind real time it runs, instead of spiralling: the frame
// rate holds and the simulation slows.
constexpr double kTargetFrame = 1.0 / 36.0;  // s: 30 fps with some room
constexpr double kMinBudget = 0.004;          // s: the physics never stops for good
constexpr double kMaxBudget = 0.025;          // s
// Most real time a frame may owe (a stalled frame, e.g. a window drag, is not
// caught up).
constexpr double kMaxFrameDebt = 0.1;     // s

}  // namespace

void GuiApp::advance_simulation(double real_dt) {
    const double dt = sim_->scene().integrator.dt;
    auto one_step = [&] {
        sim_->step();
        tracker_.update(sim_->state().time, mean_speed(sim_->state()));
    };
    if (step_once_) {
        step_once_ = false;
        apply_drag(dt);
        one_step();
        log_.event("step", "\"steps\":" + std::to_string(sim_->state().steps));
    } else if (!paused_) {
        // the physics' wall-time credit: this frame's budget plus what the
        // last frames overspent (negative). One step may cost more than a
        // budget (20 000 particles on a loaded machine, 100 000 anywhere):
        // then the next frames draw without stepping until it is paid back,
        // so the frame rate holds and the simulation runs slower.
        physics_credit_ = std::min(physics_credit_ + physics_budget_, physics_budget_);
        auto spend = [&](Clock::time_point t0) {
            physics_credit_ -= std::chrono::duration<double>(Clock::now() - t0).count();
        };
        if (fast_) {
            // as fast as possible: the whole budget, whatever it buys
            if (physics_credit_ > 0) apply_drag(std::max(dt, sim_per_real_ * real_dt));
            while (physics_credit_ > 0) {
                const auto t0 = Clock::now();
                one_step();
                spend(t0);
            }
        } else {
            sim_debt_ += std::min(real_dt, kMaxFrameDebt) * speed_;
            if (physics_credit_ > 0) apply_drag(sim_debt_);
            while (sim_debt_ >= dt) {
                if (physics_credit_ <= 0) {
                    // cannot keep up: drop what is owed (re-sync) and say so
                    sim_debt_ = 0;
                    ++resyncs_;
                    behind_ = true;
                    behind_until_ = Clock::now() + std::chrono::milliseconds(1500);
                    break;
                }
                const auto t0 = Clock::now();
                one_step();
                spend(t0);
                sim_debt_ -= dt;
            }
        }
    }
    if (behind_ && Clock::now() > behind_until_) behind_ = false;

    // plot history and rates
    const State& s = sim_->state();
    if (s.time > history_.t.back()) {
        const Energies ke = kinetic_energy(s);
        history_.add(s.time, tracker_.ubar(mean_speed(s)).value_or(NAN), ke.translational, ke.rotational,
                     sim_->potential_energy());
    }
    const auto now = Clock::now();
    rate_samples_.push_back({now, s.steps, sim_->counters().collisions, s.time, s.size()});
    while (rate_samples_.size() > 2 &&
           std::chrono::duration<double>(now - rate_samples_.front().when).count() > 1.0)
        rate_samples_.pop_front();
    const RateSample& a = rate_samples_.front();
    const double span = std::chrono::duration<double>(now - a.when).count();
    if (span > 0.2) {
        steps_per_s_ = (s.steps - a.steps) / span;
        particle_steps_per_s_ = steps_per_s_ * s.size();  // state.steps counts sub-steps
        collisions_per_s_ = (sim_->counters().collisions - a.collisions) / span;
        sim_per_real_ = (s.time - a.t) / span;
    }
}
int GuiApp::run() {
    auto last = Clock::now();
    const double min_frame = opt_.max_fps > 0 ? 1.0 / opt_.max_fps : 0.0;
    while (!quit_) {
        const auto frame_start = Clock::now();
        const double real_dt = std::chrono::duration<double>(frame_start - last).count();
        last = frame_start;
        log_.set_clock(frame_, sim_->state().time);

        SDL_Event e;
        while (SDL_PollEvent(&e)) {
            ImGui_ImplSDL2_ProcessEvent(&e);
            handle_event(e);
        }
        if (frame_ == opt_.set_count_frame) set_count(opt_.set_count_value, "option");
        apply_wall_drag();

        int ww = 0, wh = 0, dw = 0, dh = 0;
        SDL_GetWindowSize(window_, &ww, &wh);
        SDL_GL_GetDrawableSize(window_, &dw, &dh);
        fb_scale_ = ww > 0 ? static_cast<float>(dw) / ww : 1.0f;
        layout_ = compute_layout(static_cast<float>(ww), static_cast<float>(wh));

        const auto t0 = Clock::now();
        advance_simulation(real_dt);
        log_.set_clock(frame_, sim_->state().time);
        const auto t1 = Clock::now();
        update_draw_options();
        update_measurements();
        update_trails();
        view_ = render::fit_box(sim_->scene().box, std::max(1, static_cast<int>(std::round(layout_.box.w() * fb_scale_))),
                                std::max(1, static_cast<int>(std::round(layout_.box.h() * fb_scale_))), draw_options());
        ImGui_ImplSDL2_NewFrame();
        {
            // ImGui 1.86's SDL backend reads the pointer from
            // SDL_GetGlobalMouseState, which SDL 2.26 on X11 refreshes only on
            // XInput2 raw motion -- never sent for synthetic (XTEST) input: under
            // xdotool drags froze, and after a click in the panel ImGui went on
            // seeing the pointer there (so the box got no clicks). SDL's motion
            // events are right: use them while a button is held or the pointer
            // is in the window.
            ImGuiIO& io = ImGui::GetIO();
            const bool held = io.MouseDown[0] || io.MouseDown[1] || io.MouseDown[2];
            if ((held || SDL_GetMouseFocus() == window_) && mouse_x_ >= 0)
                io.MousePos = ImVec2(mouse_x_, mouse_y_);
        }
        ImGui::NewFrame();
        build_ui();
        ImGui::Render();
        const auto t2 = Clock::now();
        draw_frame();
        if (frame_ == opt_.screenshot_frame && !opt_.screenshot_file.empty()) take_screenshot(opt_.screenshot_file);
        if (!pending_screenshot_.empty()) {
            take_screenshot(pending_screenshot_);
            pending_screenshot_.clear();
        }
        const auto t3 = Clock::now();
        SDL_GL_SwapWindow(window_);
        const auto t4 = Clock::now();

        auto sec = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
        times_ = {sec(t0, t1), sec(t1, t2), sec(t2, t3), sec(t3, t4), real_dt};
        // smoothed for display (about 0.5 s at 60 Hz)
        const double k = frame_ == 0 ? 1.0 : 0.05;
        times_avg_.sim += k * (times_.sim - times_avg_.sim);
        times_avg_.ui += k * (times_.ui - times_avg_.ui);
        times_avg_.draw += k * (times_.draw - times_avg_.draw);
        times_avg_.swap += k * (times_.swap - times_avg_.swap);
        if (frame_ > 0) times_avg_.total += (frame_ == 1 ? 1.0 : k) * (real_dt - times_avg_.total);
        // when the rest alone overruns the target (a loaded machine), the
        // physics still gets a fifth of it: the frame rate is lost anyway
        const double rest = times_avg_.ui + times_avg_.draw + times_avg_.swap;
        physics_budget_ = std::clamp(kTargetFrame - rest, std::min(kMaxBudget, std::max(kMinBudget, 0.2 * rest)), kMaxBudget);

        ++frame_;
        if (opt_.exit_after_frames >= 0 && frame_ >= opt_.exit_after_frames) quit_ = true;
        if (min_frame > 0) {
            const double spent = sec(frame_start, Clock::now());
            if (spent < min_frame)
                std::this_thread::sleep_for(std::chrono::duration<double>(min_frame - spent));
        }
    }
    log_.set_clock(frame_, sim_->state().time);
    log_.event("exit", "\"frames\":" + std::to_string(frame_) + ",\"steps\":" + std::to_string(sim_->state().steps) +
                           ",\"particles\":" + std::to_string(sim_->state().size()) +
                           ",\"resyncs\":" + std::to_string(resyncs_) +
                           ",\"ms\":{\"frame\":" + json_short(times_avg_.total * 1e3) + ",\"sim\":" +
                           json_short(times_avg_.sim * 1e3) + ",\"ui\":" + json_short(times_avg_.ui * 1e3) +
                           ",\"draw\":" + json_short(times_avg_.draw * 1e3) + ",\"swap\":" +
                           json_short(times_avg_.swap * 1e3) + "}" + ",\"steps_per_s\":" +
                           json_short(steps_per_s_) + ",\"sim_per_real\":" + json_short(sim_per_real_) +
                           ",\"budget_ms\":" + json_short(physics_budget_ * 1e3));
    save_on_exit();
    return 0;
}

}  // namespace pb::gui
