// The Python face of PySimulation: names, arguments and docstrings
// (help(particlebox.Simulation)); the stub python/particlebox/_core.pyi
// repeats the signatures for type checkers.
#include "simulation.hpp"

#include "core/measure_fields.hpp"
#include "core/scene_file.hpp"

#include <pybind11/stl.h>

namespace pb::python {

namespace {

py::dict sample_dict(const Sample& s) {
    py::dict d;
    d["t"] = s.t;
    d["ubar"] = s.ubar ? py::object(py::float_(*s.ubar)) : py::object(py::none());
    d["u_avg"] = s.u_avg;
    d["ke_translational"] = s.kinetic.translational;
    d["ke_rotational"] = s.kinetic.rotational;
    d["ke_total"] = s.kinetic.total();
    d["pe"] = s.potential;
    d["collisions"] = s.collisions;
    d["wall_hits"] = s.wall_hits;
    d["max_overlap"] = s.max_overlap;
    d["wall_work"] = s.wall_work;
    d["n"] = s.n;
    d["outflow"] = s.outflow;
    d["inflow"] = s.inflow;
    return d;
}

// A vector as a new NumPy array, reshaped to (rows, cols) when rows > 0.
py::array_t<double> array_of(const std::vector<double>& v, py::ssize_t rows = 0, py::ssize_t cols = 0) {
    py::array_t<double> a(py::ssize_t(v.size()));
    std::copy(v.begin(), v.end(), a.mutable_data());
    if (rows > 0) a.resize({rows, cols});
    return a;
}

// [measure] fields of the current state (physics.md 11.2): one sample, with the
// collisional stress of the impulses tallied since the window began (only when
// the scene's measure.fields has these cells: the passes tally them then).
py::dict fields_dict(const PySimulation& py_sim, std::optional<std::pair<int, int>> cells) {
    const Simulation& sim = py_sim.sim();
    const Scene& scene = sim.scene();
    const int nx = cells ? cells->first : int(scene.measure.fields.x());
    const int ny = cells ? cells->second : int(scene.measure.fields.y());
    if (nx < 1 || ny < 1 || nx > 4096 || ny > 4096)
        throw py::value_error("fields(nx, ny): accepted whole numbers of cells from 1 to 4096 (the scene's "
                              "measure.fields when not given), got " + std::to_string(nx) + " x " + std::to_string(ny));
    FieldAccumulator acc(nx, ny, scene.box.width, scene.box.height);
    const ImpulseTally& tally = sim.counters().interval_impulses;
    const bool tallied = tally.nx == nx && tally.ny == ny;
    acc.add(sim.state(), tallied ? tally : ImpulseTally{}, sim.state().time - sim.counters().interval_start);
    const FieldFrame f = acc.take_frame(sim.state().time);
    py::dict d;
    const py::ssize_t rows = ny, cols = nx;
    d["number_density"] = array_of(f.number_density, rows, cols);
    d["area_fraction"] = array_of(f.area_fraction, rows, cols);
    d["vx"] = array_of(f.vx, rows, cols);
    d["vy"] = array_of(f.vy, rows, cols);
    d["kT"] = array_of(f.kT, rows, cols);
    d["p_xx"] = array_of(f.p_xx, rows, cols);
    d["p_xy"] = array_of(f.p_xy, rows, cols);
    d["p_yy"] = array_of(f.p_yy, rows, cols);
    d["cell_width"] = f.cell_width;
    d["cell_height"] = f.cell_height;
    d["collisional"] = tallied;
    return d;
}

std::unique_ptr<PySimulation> make_simulation(const py::object& scene, int threads) {
    if (threads < 1 || threads > 1024) throw py::value_error("threads: accepted 1 to 1024");
    if (py::isinstance<py::str>(scene)) return std::make_unique<PySimulation>(load_scene(scene.cast<std::string>()), threads);
    if (py::hasattr(scene, "__fspath__"))  // a pathlib.Path
        return std::make_unique<PySimulation>(load_scene(scene.attr("__fspath__")().cast<std::string>()), threads);
    return std::make_unique<PySimulation>(scene.cast<const Scene&>(), threads);
}

}  // namespace

void bind_simulation(py::module_& m) {
    py::class_<PySimulation>(m, "Simulation", R"doc(
A simulation of a scene, stepped from Python.

Simulation(scene, threads=1): `scene` is a Scene (load_scene) or the name or
path load_scene accepts. The particles are set up as `particlebox run` sets
them up, and stepping with step() or run() takes the same steps as its run
loop, so the same scene and seed give the same state bit for bit.

The state arrays (positions, velocities, omega, radii, masses, ids, groups)
are read-only NumPy views of the simulation's storage: no copy, and they
follow every step. Rows are in storage order, which above 4096 particles is
re-sorted by grid cell every 1000 steps and changes when particles leave or
enter: match rows through `ids`. In a scene whose particle count can change
(open sides, outlets, inlets) a view held across a step becomes a snapshot
of the state it was taken from (its memory stays valid); take it again after
each step. Change the state through the setters, which validate.
)doc")
        .def(py::init(&make_simulation), py::arg("scene"), py::arg("threads") = 1)
        .def("step", &PySimulation::step, py::arg("n") = 1, R"doc(
Advance by n steps of integrator.dt.

The GIL is released while stepping, so other Python threads (and other
simulations) run meanwhile. Ctrl-C raises KeyboardInterrupt at the next step
boundary (within a step's time, or 2 ms); the state is then that of a whole
step. Raises SimulationError if the state becomes invalid (checked every
run.output_interval of simulated time, as the run loop does).
)doc")
        .def("run", &PySimulation::run, py::arg("t") = py::none(), R"doc(
Advance to simulated time t (s).

With t=None: to run.t_max, stopping early once Ubar reaches run.stop_at_ubar
(as `particlebox run` does). The GIL is released; Ctrl-C raises
KeyboardInterrupt at a step boundary.
)doc")
        .def_property_readonly("time", [](const PySimulation& s) { return s.sim().state().time; },
                               "Simulated time, s.")
        .def_property_readonly("steps", [](const PySimulation& s) { return s.sim().state().steps; },
                               "Steps taken since t = 0.")
        .def_property_readonly("count", [](const PySimulation& s) { return s.sim().state().size(); },
                               "The number of particles in the box now.")
        .def_property_readonly("tau", [](const PySimulation& s) { return s.tracker().tau(); },
                               "tau, s: the first time Ubar reached run.tau_threshold (interpolated between steps); "
                               "None until then.")
        .def_property_readonly("ubar", &PySimulation::ubar,
                               "Ubar = U/U(0), the mean speed over the mean speed at t = 0; None when U(0) = 0.")
        .def_property_readonly("u_initial", [](const PySimulation& s) { return s.tracker().u_initial(); },
                               "U(0), the mean speed at t = 0 (or when the velocities were last set at step 0), m/s.")
        .def_property_readonly("kinetic_energy",
                               [](const PySimulation& s) { return kinetic_energy(s.sim().state()).total(); },
                               "Kinetic energy, translational + rotational, J.")
        .def_property_readonly("potential_energy", [](const PySimulation& s) { return s.sim().potential_energy(); },
                               "Potential energy of gravity (with buoyancy), J.")
        .def_property_readonly("discharged",
                               [](const PySimulation& s) { return s.sim().open_boundaries().state().discharged; },
                               "Particles that left through open sides and outlets so far.")
        .def_property_readonly("inserted",
                               [](const PySimulation& s) { return s.sim().open_boundaries().state().inserted; },
                               "Particles inlets (and recirculation) put in so far.")
        .def_property_readonly(
            "counters",
            [](const PySimulation& s) {
                const Counters& c = s.sim().counters();
                py::dict d;
                d["collisions"] = c.collisions;
                d["wall_hits"] = c.wall_hits;
                d["max_overlap"] = c.max_overlap;
                d["fast_steps"] = c.fast_steps;
                d["wall_work"] = c.total_wall_work();
                return d;
            },
            "Counters so far: collisions and wall_hits (impacts), max_overlap (relative to the smaller radius), "
            "fast_steps (steps in which a particle moved more than the smallest radius), wall_work (J).")
        .def("sample", [](const PySimulation& s) { return sample_dict(s.sample()); }, R"doc(
The measurements of the current state, as a row of
timeseries.csv: t, ubar, u_avg, ke_translational, ke_rotational, ke_total, pe,
collisions, wall_hits, max_overlap, wall_work, n, outflow, inflow.
)doc")
        .def_property_readonly("kT", [](const PySimulation& s) { return granular_temperature(s.sim().state()); },
                               "Granular temperature kT (J): the fluctuation kinetic energy per particle, (1/N) sum "
                               "1/2 m |v - u|^2 about the centre-of-mass velocity u (physics.md 11.2).")
        .def_property_readonly(
            "pressure",
            [](const PySimulation& s) -> py::object {
                if (!s.sim().scene().measure.pressure) return py::none();
                return py::float_(s.sample().pressure);
            },
            "The virial pressure (N/m, physics.md 11.2): the kinetic term now plus the pair impulses since the "
            "window began (the start, or reset_measurements()); None unless the scene has measure.pressure = true.")
        .def_property_readonly(
            "wall_pressure",
            [](const PySimulation& s) -> py::object {
                if (!s.sim().scene().measure.pressure) return py::none();
                return array_of(s.sample().wall_pressure);
            },
            "The pressure on each side (left, right, floor, ceiling) and each [[wall]] since the window began (N/m), "
            "a float64 array; None unless measure.pressure = true.")
        .def("reset_measurements", [](PySimulation& s) { s.reset_measurements(); },
             "Starts a new window for pressure, wall_pressure and the fields' collisional stress.")
        .def_property_readonly(
            "energy_budget",
            [](const PySimulation& s) -> py::object {
                const EnergyBudget* budget = s.sim().energy_budget();
                if (!budget) return py::none();
                const EnergyBudgetTerms t = budget->terms(s.sim().state(), s.sim().forces());
                py::dict d;
                d["w_walls"] = t.w_walls;
                d["w_fluid"] = t.w_fluid;
                d["d_fluid"] = t.d_fluid;
                d["d_impacts"] = t.d_impacts;
                d["e_numerical"] = t.e_numerical;
                d["e_boundary"] = t.e_boundary;
                d["residual"] = t.residual;
                return d;
            },
            "The energy budget since the start (J, physics.md 11.3) as a dict: w_walls, w_fluid, d_fluid, d_impacts, "
            "e_numerical, e_boundary and the residual (zero to rounding); None unless measure.energy_budget = true.")
        .def(
            "fields",
            [](const PySimulation& s, std::optional<int> nx, std::optional<int> ny) {
                if (nx.has_value() != ny.has_value()) throw py::value_error("fields(nx, ny): give both or neither");
                return fields_dict(s, nx ? std::optional<std::pair<int, int>>({*nx, *ny}) : std::nullopt);
            },
            py::arg("nx") = py::none(), py::arg("ny") = py::none(), R"doc(
The coarse-grained fields of the current state on nx x ny cells (default: the
scene's measure.fields), physics.md 11.2: a dict of (ny, nx) float64 arrays,
row 0 at the floor -- number_density (1/m^2), area_fraction, vx, vy (m/s),
kT (J), p_xx, p_xy, p_yy (N/m) -- and cell_width, cell_height (m). The
stress's collisional part (the impulses since the window began) is there only
when the scene's measure.fields has these cells ("collisional": True).
)doc")
        .def(
            "speed_histogram",
            [](const PySimulation& s, int bins) {
                if (bins < 1 || bins > 100000) throw py::value_error("speed_histogram(bins): accepted 1 to 100000");
                const State& st = s.sim().state();
                std::vector<double> speeds;
                append_peculiar_speeds(st, speeds);
                double mass = 0.0;
                for (double m : st.mass) mass += m;
                mass = st.size() ? mass / double(st.size()) : 0.0;
                const SpeedHistogram h = speed_histogram(speeds, granular_temperature(st), mass, bins);
                py::dict d;
                d["lower"] = array_of(h.lower);
                d["upper"] = array_of(h.upper);
                d["v"] = array_of(h.centre);
                std::vector<double> counts(h.count.begin(), h.count.end());
                d["count"] = array_of(counts);
                d["density"] = array_of(h.density);
                d["maxwell_boltzmann"] = array_of(h.maxwell_boltzmann);
                d["kT"] = h.kT;
                d["mass"] = h.mass;
                return d;
            },
            py::arg("bins") = 40, R"doc(
The speeds |v - u| of the current state about the centre-of-mass velocity in
bins of equal width from 0 to the largest (physics.md 11.2): a dict of arrays
lower, upper, v (centres), count, density (integrates to 1) and
maxwell_boltzmann, the 2D density (m v/kT) exp(-m v^2/(2 kT)) at this kT and
the mean mass; and kT, mass.
)doc")
        .def_property_readonly("scene", [](const PySimulation& s) { return s.sim().scene(); },
                               "The scene (a copy), every default filled in.")
        .def_property("threads", [](const PySimulation& s) { return s.sim().threads(); }, &PySimulation::set_threads,
                      "Threads for the particle loops; results are the same bit for bit with any number.")
        .def_property_readonly("positions", &PySimulation::positions,
                               "(N, 2) float64 read-only view: centres x, y, m (box corner at the origin).")
        .def_property_readonly("velocities", &PySimulation::velocities, "(N, 2) float64 read-only view: vx, vy, m/s.")
        .def_property_readonly("omega", &PySimulation::omega,
                               "(N,) float64 read-only view: spins, rad/s, counter-clockwise positive.")
        .def_property_readonly("radii", &PySimulation::radii, "(N,) float64 read-only view: radii, m.")
        .def_property_readonly("masses", &PySimulation::masses, "(N,) float64 read-only view: masses, kg.")
        .def_property_readonly("ids", &PySimulation::ids,
                               "(N,) int32 read-only view: stable particle ids (the rows of final_state.csv).")
        .def_property_readonly("groups", &PySimulation::groups,
                               "(N,) int32 read-only view: each particle's population, 0 for [particles], 1 + k for the scene's [[group]] k.")
        .def_property_readonly(
            "angles",
            [](const PySimulation& s) {
                const State& st = s.sim().state();
                py::array_t<double> a(py::ssize_t(st.size()));
                for (std::size_t i = 0; i < st.size(); ++i) a.mutable_data()[i] = angle_at(st, i);
                return a;
            },
            "(N,) float64 (a copy): each particle's angle, rad.")
        .def("set_positions", &PySimulation::set_positions, py::arg("positions"), R"doc(
New centres, an (N, 2) array of finite numbers inside the
box (m). The views see the change. Raises ValueError (TypeError for
non-numbers) naming what was expected.
)doc")
        .def("set_velocities", &PySimulation::set_velocities, py::arg("velocities"), R"doc(
New velocities, an (N, 2) array of finite numbers (m/s).
At step 0 the new velocities are the initial ones: U(0), Ubar and tau refer
to them. Raises ValueError (TypeError for non-numbers) naming what was
expected.
)doc")
        .def("set_omega", &PySimulation::set_omega, py::arg("omega"), R"doc(
New spins, an (N,) array of finite numbers (rad/s).
)doc")
        .def("set_radii", &PySimulation::set_radii, py::arg("radii"), R"doc(
New radii, an (N,) array, each 0 < r <= half the box's shorter side (m).
Each particle keeps its density (its mass and moment of inertia follow,
m ~ r^3); overlaps this makes are pushed apart by the next step. Raises
ValueError naming the row.
)doc")
        .def("set_masses", &PySimulation::set_masses, py::arg("masses"), R"doc(
New masses, an (N,) array of numbers > 0 (kg). Each particle keeps its
radius; its moment of inertia follows. Raises ValueError naming the row.
)doc")
        .def("render", &PySimulation::render, py::arg("width") = 1280, py::arg("height") = 720,
             py::arg("color") = "speed", py::arg("overlay") = "auto", R"doc(
The current state drawn off-screen (OSMesa) as `particlebox run --frames`
draws it, an (height, width, 3) uint8 RGB array, top row first. color: speed,
spin or flat (as --color; the automatic scale follows this simulation's
frames); overlay: auto, side, top, bottom or off (as --overlay).
)doc")
        .def("__repr__", [](const PySimulation& s) {
            return "<particlebox.Simulation '" + s.sim().scene().name + "': " + std::to_string(s.sim().state().size()) +
                   " particles at t = " + std::to_string(s.sim().state().time) + " s>";
        });
}

}  // namespace pb::python
