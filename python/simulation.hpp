// particlebox.Simulation: a core Simulation stepped from Python, with the
// run loop's tau tracking and guard, its state as read-only NumPy views and
// setters that validate.
//
// The views (positions, velocities, omega, radii, masses, ids) point into the
// State's std::vectors: no copy, and they follow every step. Their base is a
// "generation" object the Simulation owns; while any view of it is alive and
// its storage would go away -- the Simulation is deleted, or a step of a scene
// with open sides, outlets or inlets may add or remove particles (and so
// reallocate) -- the storage is moved into the generation first (a std::vector
// move keeps its buffer), so an old view never dangles: it becomes a snapshot
// of the state it was taken from, and the next `sim.positions` is a view of
// the new storage. Scenes without open boundaries never change N, so their
// views stay live for the life of the Simulation.
#pragma once

#include "core/metrics.hpp"
#include "core/run_loop.hpp"
#include "core/scene.hpp"
#include "core/simulation.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <atomic>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#ifdef PARTICLEBOX_HAVE_RENDER
#include "render/offscreen_renderer.hpp"
#include "render/run_frame.hpp"
#endif

namespace pb::python {

namespace py = pybind11;

// The state became invalid (a NaN, a centre outside the box): particlebox.SimulationError.
struct SimulationFailure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

class PySimulation {
public:
    PySimulation(const Scene& scene, int threads);
    ~PySimulation();
    PySimulation(const PySimulation&) = delete;
    PySimulation& operator=(const PySimulation&) = delete;

    void step(long n);
    void run(std::optional<double> t);

    const Simulation& sim() const { return sim_; }
    const TauTracker& tracker() const { return tracker_; }
    std::optional<double> ubar() const;
    Sample sample() const { return take_sample(sim_, tracker_); }
    // [measure]: a new window for the pressure's impulses (Simulation::reset_interval).
    void reset_measurements() { sim_.reset_interval(); }

    // The views (see the file comment).
    py::array positions();
    py::array velocities();
    py::array omega();
    py::array radii();
    py::array masses();
    py::array ids();
    py::array groups();

    void set_positions(const py::object& values);
    void set_velocities(const py::object& values);
    void set_omega(const py::object& values);
    void set_radii(const py::object& values);
    void set_masses(const py::object& values);

    void set_threads(int threads);
    py::array render(int width, int height, const std::string& color, const std::string& overlay);

private:
    // Marks the Simulation busy for one call; a second thread gets RuntimeError.
    class Busy {
    public:
        explicit Busy(PySimulation& s);
        ~Busy() { s_.busy_.store(false); }

    private:
        PySimulation& s_;
    };

    void one_step();                 // the run loop's step: step, angles, tau
    void check_guard();              // at output intervals, as the run loop
    bool views_alive() const;
    void retire_storage(bool keep_copy);  // moves the storage into the views' generation
    py::array view(const void* data, const py::dtype& type, std::vector<py::ssize_t> shape,
                   std::vector<py::ssize_t> strides);
    void restart_tracker();
    // Writes rows of `values` (validated: shape (N, columns), finite) through `put`.
    template <class Put>
    void set_rows(const char* name, const char* what, const py::object& values, int columns, Put&& put);

    Simulation sim_;
    TauTracker tracker_;
    double next_output_ = 0.0;  // s: the next time the guard looks at the state
    py::object generation_;     // the base of the current views (a capsule)
    std::atomic<bool> busy_{false};
#ifdef PARTICLEBOX_HAVE_RENDER
    std::unique_ptr<render::OffscreenRenderer> renderer_;
    std::optional<render::RunColorScale> scale_;
    std::string scale_mode_;
#endif
};

void bind_simulation(py::module_& m);

}  // namespace pb::python
