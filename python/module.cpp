// particlebox._core: the compiled half of the particlebox package. Scenes,
// the Simulation (simulation_binding.cpp) and the studies library's run,
// sweep and trade-off; particlebox/__init__.py turns their results into
// dicts and is the documented interface (README "Python").
#include "interrupt.hpp"
#include "simulation.hpp"

#include "studies/run_directory.hpp"
#include "studies/sweep.hpp"
#include "studies/sweep_run.hpp"
#include "studies/tradeoff.hpp"

#include "core/builtin_scenes.hpp"
#include "core/parallel.hpp"
#include "core/scene_file.hpp"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>

namespace pb::python {

namespace {

namespace fs = std::filesystem;

// `particlebox run` into a directory; returns what the caller reports.
py::dict run_into_directory(const Scene& scene, const std::string& out_text, int threads, double checkpoint_every,
                            bool force) {
    const fs::path out = out_text.empty() ? studies::default_run_dir(scene) : fs::path(out_text);
    studies::check_run_dir_free(out, force);
    if (!(checkpoint_every >= 0.0)) throw SceneError("--checkpoint-every: accepted a number of seconds > 0");
    const studies::RunDirectoryResult done = run_interruptibly([&](const studies::Cancellation& cancel) {
        studies::RunDirectoryOptions options;
        options.threads = threads > 0 ? threads : kAutoThreads;
        options.checkpoint_every = checkpoint_every;
        options.cancel = &cancel;
        return studies::write_run_directory(scene, out, options);
    });
    py::dict d;
    d["out"] = out.string();
    d["failure"] = done.result.failure;
    d["fast_steps"] = done.counters.fast_steps;
    return d;
}

struct SweepRun {
    studies::Sweep sweep;
    std::vector<studies::SweepRecord> records;
};

SweepRun sweep_runs(const std::string& scene, const std::vector<std::string>& vary, int seeds, int jobs,
                    const std::vector<std::string>& overrides, const std::string& tmax, const std::string& out) {
    studies::SweepSpec spec;
    spec.scene = scene;
    spec.vary = vary;
    spec.seeds = seeds;
    spec.overrides = overrides;
    spec.tmax = tmax;
    if (seeds < 1) throw SceneError("--seeds " + std::to_string(seeds) + ": accepted 1 or more");
    SweepRun r{studies::build_sweep(spec), {}};
    const fs::path dir = out;
    if (!out.empty()) {
        studies::claim_sweep_dir(dir, r.sweep, true);
        r.records = studies::read_sweep_records(r.sweep, dir);
    }
    studies::SweepOutcome outcome = run_interruptibly([&](const studies::Cancellation& cancel) {
        studies::SweepExecution run;
        run.jobs = jobs;
        run.cancel = &cancel;
        run.dir = dir;
        return studies::run_sweep(r.sweep, run, r.records);
    });
    r.records = std::move(outcome.records);
    if (!out.empty()) studies::write_sweep_tables(dir, studies::sweep_tables(r.sweep, r.records));
    return r;
}

// One dict per run, the columns of runs.csv at full precision.
py::list sweep_records(const SweepRun& r) {
    py::list rows;
    const auto specs = r.sweep.runs();
    for (std::size_t i = 0; i < specs.size(); ++i) {
        const studies::RunSpec& spec = specs[i];
        const studies::SweepRecord& rec = r.records.at(i);
        py::dict d;
        d["run"] = spec.id;
        for (std::size_t a = 0; a < r.sweep.axes.size(); ++a) {
            double v = 0.0;
            if (studies::number_from_text(spec.values[a], v)) d[py::str(r.sweep.axes[a].key)] = v;
            else d[py::str(r.sweep.axes[a].key)] = spec.values[a];
        }
        d["seed"] = spec.seed;
        auto number = [](double v) { return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none()); };
        d["tau"] = rec.complete && rec.tau ? py::object(py::float_(*rec.tau)) : py::object(py::none());
        d["t_end"] = rec.complete ? number(rec.t_end) : py::object(py::none());
        d["steps"] = rec.complete ? py::object(py::int_(rec.steps)) : py::object(py::none());
        d["wall_seconds"] = rec.complete ? number(rec.wall_seconds) : py::object(py::none());
        d["complete"] = rec.complete;
        rows.append(d);
    }
    return rows;
}

py::dict tradeoff(const Scene& base, int seeds, const std::vector<double>& dts, const std::vector<std::string>& methods,
                  const std::vector<int>& iterations, int jobs, double budget, const std::string& reference,
                  int reference_seeds) {
    const studies::TradeoffStudy study = run_interruptibly([&](const studies::Cancellation& cancel) {
        studies::TradeoffRequest request;
        request.seeds = seeds;
        request.dts = dts;
        request.methods = methods;
        request.iterations = iterations;
        request.jobs = jobs;
        request.budget = budget;
        request.reference = reference;
        request.reference_seeds = reference_seeds;
        request.cancel = &cancel;
        return studies::run_tradeoff(base, request);
    });
    py::dict d;
    d["csv"] = studies::tradeoff_csv(study);
    py::list recs;
    for (const studies::Recommendation& r : study.recommendations) {
        py::dict x;
        x["tolerance"] = r.tolerance;
        x["within"] = r.within;
        x["consistent"] = r.consistent;
        x["best"] = r.best;
        recs.append(x);
    }
    d["recommendations"] = recs;
    d["reference"] = study.event_driven ? "event-driven" : (study.coarse >= 0 ? "richardson" : "finest");
    d["uses_tau"] = study.use_tau;
    return d;
}

}  // namespace

}  // namespace pb::python

PYBIND11_MODULE(_core, m) {
    namespace py = pybind11;
    using namespace pb;
    using namespace pb::python;
    m.doc() = "The compiled core of particlebox (use the particlebox package).";

    // SceneError: bad input, one line naming the file or option, the key, what was
    // wrong and what is accepted (the command line's exit-2 messages)
    static py::exception<SceneError> scene_error(m, "SceneError", PyExc_ValueError);
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const SceneError& e) {
            scene_error(e.what());
        } catch (const studies::StudyInterrupted& e) {
            PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
        }
    });
    static py::exception<SimulationFailure> simulation_error(m, "SimulationError", PyExc_RuntimeError);

    py::class_<Scene>(m, "Scene", R"doc(
A scene: every parameter of a simulation, defaults filled in (load_scene).
)doc")
        .def_property_readonly("name", [](const Scene& s) { return s.name; }, "The scene's name.")
        .def_property_readonly("description", [](const Scene& s) { return s.description; }, "What it shows.")
        .def_property_readonly("source", [](const Scene& s) { return s.source; },
                               "Where it came from: a file, or builtin:<name>.")
        .def("to_toml", &scene_to_toml, "The fully resolved scene as TOML (as scene.toml of a run).")
        .def("to_json", &scene_to_json, "The fully resolved scene as JSON (as in summary.json).")
        .def("__repr__", [](const Scene& s) { return "<particlebox.Scene '" + s.name + "' from " + s.source + ">"; });

    m.def("_load_scene", [](const std::string& name_or_path, const std::vector<std::string>& overrides) {
        return load_scene(name_or_path, overrides);
    });
    m.def("_builtin_scenes", [] {
        std::vector<std::string> names;
        for (const auto& s : builtin_scenes()) names.push_back(s.name);
        return names;
    });
    bind_simulation(m);
    m.def("_run", &run_into_directory);
    m.def("_sweep", [](const std::string& scene, const std::vector<std::string>& vary, int seeds, int jobs,
                       const std::vector<std::string>& overrides, const std::string& tmax, const std::string& out) {
        return sweep_records(sweep_runs(scene, vary, seeds, jobs, overrides, tmax, out));
    });
    m.def("_tradeoff", &tradeoff);
    m.attr("_has_render") =
#ifdef PARTICLEBOX_HAVE_RENDER
        true;
#else
        false;
#endif
}
