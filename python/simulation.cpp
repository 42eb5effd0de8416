#include "simulation.hpp"

#include "interrupt.hpp"

#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>

namespace pb::python {

namespace {

// What a generation keeps once the Simulation's storage has moved on.
struct Generation {
    State retired;
};

py::object new_generation() {
    return py::capsule(new Generation(), [](void* p) { delete static_cast<Generation*>(p); });
}

void make_read_only(py::array& a) { py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_; }

std::string shape_text(const py::array& a) {
    std::string s = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
    return s + (a.ndim() == 1 ? ",)" : ")");
}

}  // namespace

PySimulation::Busy::Busy(PySimulation& s) : s_(s) {
    if (s_.busy_.exchange(true))
        throw std::runtime_error("this Simulation is busy in another thread (step, run or render); "
                                 "give each thread its own Simulation");
}

PySimulation::PySimulation(const Scene& scene, int threads) : sim_(scene), generation_(new_generation()) {
    sim_.set_threads(threads);
    restart_tracker();
}

PySimulation::~PySimulation() {
    // views may outlive the Simulation: they keep its storage
    if (views_alive()) retire_storage(false);
}

void PySimulation::restart_tracker() {
    // as run_simulation_with_hooks does at the start of a run
    tracker_ = TauTracker(sim_.scene().run);  // the threshold and run.ubar_reference
    tracker_.start(sim_.state().time, mean_speed(sim_.state(), sim_.threads()));
    next_output_ = sim_.state().time + sim_.scene().run.output_interval;
}

std::optional<double> PySimulation::ubar() const {
    return tracker_.ubar(mean_speed(sim_.state(), sim_.threads()));
}

void PySimulation::set_threads(int threads) {
    if (threads < 1 || threads > 1024) throw py::value_error("threads: accepted 1 to 1024");
    Busy busy(*this);
    sim_.set_threads(threads);
}

// The step of run_simulation_with_hooks (core/run_loop.cpp), so that the
// same scene and seed give the same state bit for bit: step, the angles
// brought up to date, tau tracked until reached.
void PySimulation::one_step() {
    sim_.step();
    sim_.advance_angles();
    if (!tracker_.reached()) tracker_.update(sim_.state().time, mean_speed(sim_.state(), sim_.threads()));
}

void PySimulation::check_guard() {
    const double t = sim_.state().time;
    const double interval = sim_.scene().run.output_interval;
    if (t < next_output_ - 1e-9 * interval) return;
    next_output_ = interval * (std::floor(t / interval + 1e-9) + 1.0);
    const std::string failure = find_invalid_particle(sim_);
    if (!failure.empty()) throw SimulationFailure("the run failed: " + failure);
}

void PySimulation::step(long n) {
    if (n < 0) throw py::value_error("step(n): n must be >= 0, got " + std::to_string(n));
    Busy busy(*this);
    if (n == 0) return;
    // a step may add or remove particles: views taken before it keep their storage
    if (sim_.open_boundaries().active() && views_alive()) retire_storage(true);
    using Clock = std::chrono::steady_clock;
    std::optional<py::error_already_set> raised;
    {
        py::gil_scoped_release released;
        // Python's signal handlers are asked between steps, every 2 ms (each
        // step if steps are slower): Ctrl-C stops within a step's time
        auto last_check = Clock::now();
        for (long i = 0; i < n; ++i) {
            one_step();
            check_guard();
            if (i + 1 < n && Clock::now() - last_check >= std::chrono::milliseconds(2)) {
                raised = pending_python_exception();
                if (raised) break;
                last_check = Clock::now();
            }
        }
    }
    if (raised) throw std::move(*raised);
}

void PySimulation::run(std::optional<double> t) {
    const RunParams& params = sim_.scene().run;
    const double t_end = t ? *t : params.t_max;
    if (!std::isfinite(t_end)) throw py::value_error("run(t): t must be finite");
    Busy busy(*this);
    if (sim_.open_boundaries().active() && views_alive()) retire_storage(true);
    // the loop condition and early stop of run_simulation_with_hooks
    const double t_stop = t_end - 0.5 * sim_.scene().integrator.dt;
    const bool stop_early = !t && params.stop_at_ubar > 0.0 && tracker_.defined();
    using Clock = std::chrono::steady_clock;
    std::optional<py::error_already_set> raised;
    {
        py::gil_scoped_release released;
        auto last_check = Clock::now();
        while (sim_.state().time < t_stop) {
            sim_.step();
            sim_.advance_angles();
            if (!tracker_.reached() || stop_early) {
                const double u = mean_speed(sim_.state(), sim_.threads());
                tracker_.update(sim_.state().time, u);
                if (stop_early && u / tracker_.u_initial() <= params.stop_at_ubar) break;
            }
            check_guard();
            if (Clock::now() - last_check >= std::chrono::milliseconds(2)) {
                raised = pending_python_exception();
                if (raised) break;
                last_check = Clock::now();
            }
        }
    }
    if (raised) throw std::move(*raised);
}

// ---- views

bool PySimulation::views_alive() const { return Py_REFCNT(generation_.ptr()) > 1; }

void PySimulation::retire_storage(bool keep_copy) {
    auto* g = static_cast<Generation*>(py::capsule(generation_).get_pointer());
    State& s = sim_.edit_state();  // the angles are up to date after every step: nothing changes
    g->retired = std::move(s);     // the views' buffers move with it
    if (keep_copy) s = g->retired;
    generation_ = new_generation();
}

py::array PySimulation::view(const void* data, const py::dtype& type, std::vector<py::ssize_t> shape,
                             std::vector<py::ssize_t> strides) {
    // another thread's step may be moving the storage
    if (busy_.load()) throw std::runtime_error("this Simulation is busy in another thread (step, run or render)");
    if (shape[0] == 0) data = nullptr;  // an empty vector's data() may be null: numpy allocates
    py::array a(type, std::move(shape), std::move(strides), data, data ? generation_ : py::handle());
    make_read_only(a);
    return a;
}

// Eigen::Vector2d is two doubles without padding, so std::vector<Vec2> is an
// (N, 2) C-contiguous array of float64.
static_assert(sizeof(Vec2) == 2 * sizeof(double), "Vec2 must be two packed doubles");

py::array PySimulation::positions() {
    const auto& v = sim_.state().position;
    return view(v.data(), py::dtype::of<double>(), {py::ssize_t(v.size()), 2}, {sizeof(Vec2), sizeof(double)});
}
py::array PySimulation::velocities() {
    const auto& v = sim_.state().velocity;
    return view(v.data(), py::dtype::of<double>(), {py::ssize_t(v.size()), 2}, {sizeof(Vec2), sizeof(double)});
}
py::array PySimulation::omega() {
    const auto& v = sim_.state().omega;
    return view(v.data(), py::dtype::of<double>(), {py::ssize_t(v.size())}, {sizeof(double)});
}
py::array PySimulation::radii() {
    const auto& v = sim_.state().radius;
    return view(v.data(), py::dtype::of<double>(), {py::ssize_t(v.size())}, {sizeof(double)});
}
py::array PySimulation::masses() {
    const auto& v = sim_.state().mass;
    return view(v.data(), py::dtype::of<double>(), {py::ssize_t(v.size())}, {sizeof(double)});
}
py::array PySimulation::ids() {
    const auto& v = sim_.state().id;
    return view(v.data(), py::dtype::of<std::int32_t>(), {py::ssize_t(v.size())}, {sizeof(std::int32_t)});
}

// The particles' populations: 0 for [particles], 1 + k for the scene's [[group]] k.
py::array PySimulation::groups() {
    const auto& v = sim_.state().group;
    return view(v.data(), py::dtype::of<std::int32_t>(), {py::ssize_t(v.size())}, {sizeof(std::int32_t)});
}

// ---- setters

template <class Put>
void PySimulation::set_rows(const char* name, const char* what, const py::object& values, int columns, Put&& put) {
    const py::ssize_t n = py::ssize_t(sim_.state().size());
    const std::string expected = columns == 1 ? "(" + std::to_string(n) + ",)" : "(" + std::to_string(n) + ", 2)";
    py::array raw = py::array::ensure(values);
    if (!raw) throw py::type_error(std::string(name) + ": expected an array of shape " + expected + " (" + what + ")");
    const char kind = raw.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u')
        throw py::type_error(std::string(name) + ": expected numbers (" + what + "), got dtype " +
                             std::string(py::str(raw.dtype())));
    const bool shape_ok = columns == 1 ? raw.ndim() == 1 && raw.shape(0) == n
                                       : raw.ndim() == 2 && raw.shape(0) == n && raw.shape(1) == columns;
    if (!shape_ok)
        throw py::value_error(std::string(name) + ": expected shape " + expected + " (" + what + ", one row per particle), got " +
                              shape_text(raw));
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
    const double* p = a.data();
    for (py::ssize_t i = 0; i < n * columns; ++i)
        if (!std::isfinite(p[i]))
            throw py::value_error(std::string(name) + ": row " + std::to_string(i / columns) + " is not finite (" +
                                  std::to_string(p[i]) + ")");
    put(p);
}

void PySimulation::set_positions(const py::object& values) {
    Busy busy(*this);
    const BoxParams& box = sim_.scene().box;
    set_rows("set_positions", "x, y in m", values, 2, [&](const double* p) {
        const std::size_t n = sim_.state().size();
        for (std::size_t i = 0; i < n; ++i) {
            const Vec2 x(p[2 * i], p[2 * i + 1]);
            if (!sim_.boundary().inside(x))
                throw py::value_error("set_positions: row " + std::to_string(i) + " (" + std::to_string(x.x()) + ", " +
                                      std::to_string(x.y()) + ") is outside the box, accepted 0 <= x <= " +
                                      std::to_string(box.width) + ", 0 <= y <= " + std::to_string(box.height) + " m");
        }
        State& s = sim_.edit_state();
        for (std::size_t i = 0; i < n; ++i) s.position[i] = Vec2(p[2 * i], p[2 * i + 1]);
        sim_.state_changed();
    });
    if (sim_.state().steps == 0) restart_tracker();
}

void PySimulation::set_velocities(const py::object& values) {
    Busy busy(*this);
    set_rows("set_velocities", "vx, vy in m/s", values, 2, [&](const double* p) {
        State& s = sim_.edit_state();
        for (std::size_t i = 0; i < s.size(); ++i) s.velocity[i] = Vec2(p[2 * i], p[2 * i + 1]);
        sim_.state_changed();
    });
    // new initial velocities: U(0), and so Ubar and tau, refer to them
    if (sim_.state().steps == 0) restart_tracker();
}

void PySimulation::set_omega(const py::object& values) {
    Busy busy(*this);
    set_rows("set_omega", "spin in rad/s", values, 1, [&](const double* p) {
        State& s = sim_.edit_state();
        for (std::size_t i = 0; i < s.size(); ++i) s.omega[i] = p[i];
        sim_.state_changed();
    });
}

// New sizes and masses keep each particle's shape factor kappa = I / (m r^2)
// (2/5 a sphere, 1/2 a disk): set_radii keeps the density (m grows as r^3),
// set_masses the radius. Positive and finite, and a radius must fit the box.
void PySimulation::set_radii(const py::object& values) {
    Busy busy(*this);
    const BoxParams& box = sim_.scene().box;
    const double largest = 0.5 * std::min(box.width, box.height);
    set_rows("set_radii", "radii in m", values, 1, [&](const double* r) {
        const std::size_t n = sim_.state().size();
        for (std::size_t i = 0; i < n; ++i)
            if (!(r[i] > 0.0 && r[i] <= largest))
                throw py::value_error("set_radii: row " + std::to_string(i) + " (" + std::to_string(r[i]) +
                                      ") is out of range, accepted 0 < r <= " + std::to_string(largest) +
                                      " m (half the box's shorter side)");
        State& s = sim_.edit_state();
        for (std::size_t i = 0; i < n; ++i) {
            const double kappa = s.inertia[i] / (s.mass[i] * s.radius[i] * s.radius[i]);
            const double scale = r[i] / s.radius[i];
            s.radius[i] = r[i];
            s.mass[i] *= scale * scale * scale;
            s.inv_mass[i] = 1.0 / s.mass[i];
            s.inertia[i] = kappa * s.mass[i] * r[i] * r[i];
            s.inv_inertia[i] = 1.0 / s.inertia[i];
        }
        sim_.state_changed();
    });
}

void PySimulation::set_masses(const py::object& values) {
    Busy busy(*this);
    set_rows("set_masses", "masses in kg", values, 1, [&](const double* m) {
        const std::size_t n = sim_.state().size();
        for (std::size_t i = 0; i < n; ++i)
            if (!(m[i] > 0.0))
                throw py::value_error("set_masses: row " + std::to_string(i) + " (" + std::to_string(m[i]) +
                                      ") is out of range, accepted m > 0 kg");
        State& s = sim_.edit_state();
        for (std::size_t i = 0; i < n; ++i) {
            s.inertia[i] *= m[i] / s.mass[i];
            s.inv_inertia[i] = 1.0 / s.inertia[i];
            s.mass[i] = m[i];
            s.inv_mass[i] = 1.0 / m[i];
        }
        sim_.state_changed();
    });
}

// ---- render

py::array PySimulation::render(int width, int height, const std::string& color, const std::string& overlay) {
#ifdef PARTICLEBOX_HAVE_RENDER
    if (width < 16 || width > 8192 || height < 16 || height > 8192)
        throw py::value_error("render(width, height): " + std::to_string(width) + "x" + std::to_string(height) +
                              ": accepted 16..8192 pixels each (as --size)");
    const auto mode = render::color_mode_named(color);
    if (!mode) throw py::value_error("render: color " + color + ": accepted flat, speed or spin");
    const auto place = render::overlay_place_named(overlay);
    if (!place) throw py::value_error("render: overlay " + overlay + ": accepted auto, side, top, bottom or off");
    Busy busy(*this);
    // the colour scale follows this simulation's frames, as a run's do
    if (!scale_ || scale_mode_ != color) scale_.emplace(*mode), scale_mode_ = color;
    std::vector<std::uint8_t> rgba;
    {
        py::gil_scoped_release released;
        // Dear ImGui's current context (the panel's text) is one global of the
        // process: frames of different simulations are drawn one at a time
        static std::mutex one_frame_at_a_time;
        std::lock_guard<std::mutex> lock(one_frame_at_a_time);
        if (!renderer_) renderer_ = std::make_unique<render::OffscreenRenderer>(width, height);
        const State& state = sim_.state();
        const render::DrawOptions draw = scale_->next(state, state.time);
        const render::OverlayInfo info = render::run_overlay(sim_.scene(), state, ubar(), *place);
        renderer_->render_frame_rgba(state, sim_.scene(), draw, &info, width, height, rgba);
    }
    py::array_t<std::uint8_t> image({py::ssize_t(height), py::ssize_t(width), py::ssize_t(3)});
    std::uint8_t* out = image.mutable_data();
    const std::size_t pixels = std::size_t(width) * std::size_t(height);
    for (std::size_t i = 0; i < pixels; ++i) std::memcpy(out + 3 * i, rgba.data() + 4 * i, 3);
    return image;
#else
    (void)width, (void)height, (void)color, (void)overlay;
    throw std::runtime_error("render: this particlebox was built without the renderer (libosmesa6-dev, libimgui-dev)");
#endif
}

}  // namespace pb::python
