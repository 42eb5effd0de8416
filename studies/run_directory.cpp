#include "studies/run_directory.hpp"

#include "studies/json_reader.hpp"
#include "studies/measure_files.hpp"
#include "studies/output_files.hpp"
#include "studies/run.hpp"

#include "core/flow_field.hpp"
#include "core/open_boundaries.hpp"
#include "core/scene_file.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <numeric>
#include <optional>
#include <sstream>

namespace pb::studies {

namespace fs = std::filesystem;

const char* const kCheckpointFile = "checkpoint.txt";
const char* const kFinalCheckpointFile = "final_checkpoint.txt";
const char* const kTimeseriesHeader =
    "t,ubar,u_avg,ke_trans,ke_rot,ke_total,collisions,max_overlap,wall_hits,pe_gravity\n";

TimeseriesColumns timeseries_columns(const Scene& scene) {
    TimeseriesColumns c;
    c.wall_work = has_moving_walls(scene);
    c.flow = OpenBoundaries::in_scene(scene);
    c.fluid_flow = scene.fluid.flow != FlowKind::Still;
    c.settling = c.fluid_flow && scene.forces.gravity.squaredNorm() > 0.0;
    if (c.settling) c.terminal_speed = terminal_speed(scene).value_or(0.0);
    c.pressure = scene.measure.pressure;
    c.obstacles = static_cast<int>(scene.walls.size());
    c.temperature = scene.measure.temperature;
    c.energy_budget = scene.measure.energy_budget;
    return c;
}

// The columns a scene does not use are not written, so the files of scenes
// without moving walls or open boundaries stay as they always were.
std::string timeseries_header(const TimeseriesColumns& c) {
    std::string header = kTimeseriesHeader;
    header.pop_back();  // the newline
    if (c.wall_work) header += ",wall_work";
    if (c.flow) header += ",n,outflow,inflow";
    if (c.fluid_flow) header += ",strain_fraction";
    if (c.settling) header += ",settling_speed";
    if (c.settling && c.terminal_speed > 0.0) header += ",settling_ratio";
    if (c.pressure) {
        header += ",pressure,p_left,p_right,p_floor,p_ceiling";
        for (int k = 0; k < c.obstacles; ++k) header += ",p_wall" + std::to_string(k + 1);
    }
    if (c.temperature) header += ",kT";
    if (c.energy_budget) header += ",w_walls,w_fluid,d_fluid,d_impacts,e_numerical,e_boundary,budget_residual";
    return header + "\n";
}

std::string timeseries_row(const Sample& s, const TimeseriesColumns& c) {
    // Ubar's column is empty when U(0) = 0 (README, the run files)
    const std::string ubar = s.ubar ? format("%.9g", *s.ubar) : "";
    std::string extra;
    if (c.wall_work) extra += format(",%.9g", s.wall_work);
    if (c.flow)
        extra += format(",%lld,%lld,%lld", static_cast<long long>(s.n), static_cast<long long>(s.outflow),
                        static_cast<long long>(s.inflow));
    auto optional_number = [](const std::optional<double>& x) { return x ? format(",%.9g", *x) : std::string(","); };
    if (c.fluid_flow) extra += optional_number(s.strain_fraction);
    if (c.settling) extra += optional_number(s.settling_speed);
    if (c.settling && c.terminal_speed > 0.0)
        extra += optional_number(s.settling_speed ? std::optional<double>(*s.settling_speed / c.terminal_speed)
                                                  : std::nullopt);
    if (c.pressure) {
        extra += format(",%.9g", s.pressure);
        for (std::size_t k = 0; k < std::size_t(4 + c.obstacles); ++k)
            extra += format(",%.9g", k < s.wall_pressure.size() ? s.wall_pressure[k] : 0.0);
    }
    if (c.temperature) extra += format(",%.9g", s.kT);
    if (c.energy_budget) {
        const EnergyBudgetTerms b = s.energy_budget.value_or(EnergyBudgetTerms{});
        extra += format(",%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.6g", b.w_walls, b.w_fluid, b.d_fluid, b.d_impacts,
                        b.e_numerical, b.e_boundary, b.residual);
    }
    return format("%.9g,%s,%.9g,%.9g,%.9g,%.9g,%lld,%.6g,%lld,%.9g%s\n", s.t, ubar.c_str(), s.u_avg,
                  s.kinetic.translational, s.kinetic.rotational, s.kinetic.total(),
                  static_cast<long long>(s.collisions), s.max_overlap, static_cast<long long>(s.wall_hits),
                  s.potential, extra.c_str());
}

namespace {
// On a resume: the rows of a CSV file written before (or of its unfinished
// .tmp) whose first column, the time, is at most t -- what the checkpoint
// covers -- without the header.
std::string rows_up_to(const fs::path& path, double t) {
    const fs::path previous = fs::exists(path) ? path : fs::path(path.string() + ".tmp");
    const auto text = read_text_file(previous.string());
    std::istringstream lines(text ? *text : std::string());
    std::string line, kept;
    std::getline(lines, line);  // the header
    while (std::getline(lines, line))
        if (!line.empty() && std::strtod(line.c_str(), nullptr) <= t) kept += line + "\n";
    return kept;
}


std::string read_or_throw(const fs::path& p) {
    auto text = read_text_file(p.string());
    if (!text) throw SceneError(p.string() + ": cannot read it");
    return *text;
}

}  // namespace

std::string final_state_csv(const State& s, bool with_groups) {
    std::vector<std::size_t> order(s.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.id[a] < s.id[b]; });
    std::string out = with_groups ? "id,x,y,vx,vy,angle,omega,radius,mass,group\n" : "id,x,y,vx,vy,angle,omega,radius,mass\n";
    for (std::size_t i : order) {
        out += format("%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", s.id[i], s.position[i].x(),
                      s.position[i].y(), s.velocity[i].x(), s.velocity[i].y(), angle_at(s, i), s.omega[i],
                      s.radius[i], s.mass[i]);
        out += with_groups ? format(",%d\n", i < s.group.size() ? s.group[i] : 0) : std::string("\n");
    }
    return out;
}

void write_final_state(const std::string& path, const State& s, bool with_groups) {
    write_file_atomic(path, final_state_csv(s, with_groups));
}

fs::path default_run_dir(const Scene& scene) { return fs::path("out") / scene.name; }

void check_run_dir_free(const fs::path& dir, bool overwrite, const std::string& remedy) {
    std::error_code ec;
    const bool has_entries = fs::is_directory(dir, ec) && fs::directory_iterator(dir, ec) != fs::directory_iterator();
    if (has_entries && !overwrite) throw SceneError("--out " + dir.string() + " is not empty: " + remedy);
}

SavedRun load_saved_run(const fs::path& dir, std::optional<double> t_max) {
    std::error_code ec;
    const std::string what = "--resume " + dir.string();
    if (!fs::is_directory(dir, ec))
        throw SceneError(what + ": no such directory (give the --out directory of an interrupted run)");
    fs::path file = dir / kCheckpointFile;
    if (!fs::exists(file)) {
        const auto summary_text = read_text_file((dir / "summary.json").string());
        const bool complete = summary_text && summary_text->find("\"complete\": true") != std::string::npos;
        if (!complete)
            throw SceneError(what + ": no " + kCheckpointFile +
                             " there (a run writes one with --checkpoint-every, or when interrupted)");
        Json summary = parse_json(*summary_text, (dir / "summary.json").string());
        const Json* end = summary.find("t_end");
        const std::string t_end = end ? format("%.6g", end->num) : std::string("?");
        if (!fs::exists(dir / kFinalCheckpointFile))
            throw SceneError(what + ": that run is complete and keeps no " + kFinalCheckpointFile +
                             " to go on from (an older run, or a sweep's): run the scene again with a larger --tmax "
                             "(its scene.toml is there)");
        if (!t_max)
            throw SceneError(what + ": that run is complete (t = " + t_end + " s); extend it from its " +
                             kFinalCheckpointFile + " with --resume " + dir.string() + " --tmax T, T > " + t_end);
        const Json* stopped = summary.find("stopped_at_ubar");
        if (stopped && stopped->b)
            throw SceneError(what + ": that run stopped when Ubar reached run.stop_at_ubar at t = " + t_end +
                             " s, so a longer run would stop at once: run the scene again with --set "
                             "run.stop_at_ubar=0 and the --tmax you want");
        file = dir / kFinalCheckpointFile;
    }
    SavedRun saved;
    saved.scene = load_scene_file((dir / "scene.toml").string());
    saved.checkpoint = checkpoint_from_text(read_or_throw(file), file.string());
    if (t_max) {
        const double t = saved.checkpoint.state.time;
        if (!(*t_max > t))
            throw SceneError(what + " --tmax " + format("%.6g", *t_max) + ": the run is already at t = " +
                             format("%.6g", t) + " s; accepted --tmax T with T > " + format("%.6g", t));
        saved.scene.run.t_max = *t_max;
    }
    return saved;
}

std::string resume_warning(const SavedRun& saved) {
    if (!saved.scene.measure.energy_budget || saved.checkpoint.energy_budget) return "";
    return "its checkpoint has no energy-budget sums (written by an older particlebox): the budget's terms start "
           "again from zero at t = " + format("%.6g", saved.checkpoint.state.time) + " s";
}

namespace {

// Both entry points: a fresh run (no checkpoint) or a resumed one.
RunDirectoryResult run_into(const Scene& scene, std::optional<Checkpoint> checkpoint, const fs::path& out,
                            const RunDirectoryOptions& options) {
    const auto wall_start = std::chrono::steady_clock::now();
    Simulation sim = checkpoint ? Simulation(scene, checkpoint->state) : Simulation(scene);
    const TimeseriesColumns columns = timeseries_columns(scene);
    sim.set_threads(options.threads);

    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec || !fs::is_directory(out))
        throw SceneError("--out " + out.string() + ": cannot create the output directory (" + ec.message() + ")");
    // summary.json marks a complete run: an old one must not vouch for this run's files
    fs::remove(out / "summary.json", ec);

    AtomicFile timeseries((out / "timeseries.csv").string());
    RunProgress* resume_progress = nullptr;
    if (checkpoint) {
        // the rows up to the checkpoint, from the file as it was left
        const fs::path previous = fs::exists(out / "timeseries.csv") ? out / "timeseries.csv"
                                                                      : out / "timeseries.csv.tmp";
        const std::string rows = read_or_throw(previous);
        if (static_cast<std::int64_t>(rows.size()) < checkpoint->timeseries_bytes)
            throw SceneError(previous.string() + ": shorter than the checkpoint says; cannot resume");
        timeseries.write(rows.substr(0, checkpoint->timeseries_bytes));
        restore_checkpoint(sim, *checkpoint);
        resume_progress = &checkpoint->progress;
    } else {
        timeseries.write(timeseries_header(columns));
    }
    // (on a resume too: an extended run's t_max is the new one)
    write_file_atomic((out / "scene.toml").string(), scene_to_toml(scene));
    fs::remove(out / kFinalCheckpointFile, ec);  // it vouches for a complete run's end only

    const double energy_start = checkpoint ? checkpoint->progress.initial_energy : mechanical_energy(sim);
    auto save_checkpoint = [&](const Simulation& s, RunProgress progress) {
        progress.initial_energy = energy_start;
        write_file_atomic((out / kCheckpointFile).string(),
                          checkpoint_to_text(s, progress, timeseries.flushed_size()));
    };

    // [measure] groups: groups.csv, a row per population at every timeseries
    // row (on a resume, the rows up to the checkpoint are kept)
    std::optional<AtomicFile> groups_file;
    if (scene.measure.groups) {
        const fs::path path = out / "groups.csv";
        std::string kept = "t,group,count,mean_height,mean_speed,kT\n";
        if (checkpoint) kept += rows_up_to(path, checkpoint->state.time);
        groups_file.emplace(path.string());
        groups_file->write(kept);
    }
    auto write_groups = [&](const Sample& s) {
        const auto stats = group_statistics(sim.state(), scene.population_count());
        std::string rows;
        for (int g = 0; g < scene.population_count(); ++g)
            rows += format("%.9g,%s,%lld,%.9g,%.9g,%.9g\n", s.t, scene.population_name(g).c_str(),
                           static_cast<long long>(stats[g].count), stats[g].mean_height, stats[g].mean_speed,
                           stats[g].kT);
        groups_file->write(rows);
    };

    // [measure] trajectories: trajectories.csv, the chosen particles at t = 0,
    // at the first step on or after every trajectory interval, and at the end
    std::optional<AtomicFile> trajectory_file;
    std::vector<std::int32_t> trajectory_ids;
    for (const double id : scene.measure.trajectories) trajectory_ids.push_back(static_cast<std::int32_t>(id));
    std::sort(trajectory_ids.begin(), trajectory_ids.end());
    trajectory_ids.erase(std::unique(trajectory_ids.begin(), trajectory_ids.end()), trajectory_ids.end());
    const double trajectory_interval =
        scene.measure.trajectory_interval > 0.0 ? scene.measure.trajectory_interval : scene.run.output_interval;
    double next_trajectory = 0.0, last_trajectory = -1.0;
    auto write_trajectories = [&](const State& st) {
        std::vector<std::size_t> index_of(trajectory_ids.size(), st.size());
        for (std::size_t i = 0; i < st.size(); ++i) {
            const auto at = std::lower_bound(trajectory_ids.begin(), trajectory_ids.end(), st.id[i]);
            if (at != trajectory_ids.end() && *at == st.id[i]) index_of[std::size_t(at - trajectory_ids.begin())] = i;
        }
        std::string rows;
        for (std::size_t k = 0; k < trajectory_ids.size(); ++k) {
            const std::size_t i = index_of[k];
            if (i == st.size()) continue;  // not (or no longer) in the box
            rows += format("%.17g,%d,%.17g,%.17g,%.17g,%.17g,%.17g\n", st.time, st.id[i], st.position[i].x(),
                           st.position[i].y(), st.velocity[i].x(), st.velocity[i].y(), st.omega[i]);
        }
        trajectory_file->write(rows);
        last_trajectory = st.time;
        next_trajectory = trajectory_interval * (std::floor(st.time / trajectory_interval + 1e-9) + 1.0);
    };
    if (!trajectory_ids.empty()) {
        const fs::path path = out / "trajectories.csv";
        std::string kept = "t,id,x,y,vx,vy,omega\n";
        if (checkpoint) kept += rows_up_to(path, checkpoint->state.time);
        trajectory_file.emplace(path.string());
        trajectory_file->write(kept);
        if (checkpoint) {
            last_trajectory = sim.state().time;
            next_trajectory = trajectory_interval * (std::floor(last_trajectory / trajectory_interval + 1e-9) + 1.0);
        } else {
            write_trajectories(sim.state());
        }
    }
    // [measure] fields and speed_histogram (studies/measure_files.hpp); the
    // speeds are those of the rows in the second half of run.t_max (at most
    // kMaxSpeeds of them)
    std::optional<FieldWriter> field_writer;
    if (scene.measure.has_fields()) field_writer.emplace(scene, out);
    constexpr std::size_t kMaxSpeeds = 20000000;
    std::vector<double> speeds;
    double speed_kT_sum = 0.0;
    long speed_rows = 0;
    auto add_speeds = [&](const Sample& s) {
        if (s.t <= 0.5 * scene.run.t_max || speeds.size() + sim.state().size() > kMaxSpeeds) return;
        append_peculiar_speeds(sim.state(), speeds);
        speed_kT_sum += granular_temperature(sim.state());
        ++speed_rows;
    };

    RunHooks hooks;
    if (trajectory_file)
        hooks.on_step = [&](const Simulation& s) {
            if (s.state().time >= next_trajectory - 1e-9 * trajectory_interval) write_trajectories(s.state());
        };
    std::vector<std::pair<double, std::pair<double, double>>> measured;  // t, (pressure, kT): the summary's means
    hooks.on_sample = [&](const Sample& s) {
        if (groups_file) write_groups(s);
        if (field_writer)
            field_writer->add(sim.state(), sim.counters().interval_impulses, s.t - sim.counters().interval_start);
        if (scene.measure.speed_histogram) add_speeds(s);
        timeseries.write(timeseries_row(s, columns));
        if (columns.pressure || columns.temperature) measured.push_back({s.t, {s.pressure, s.kT}});
        if (options.on_sample) options.on_sample(sim, s);
    };
    const Cancellation* cancel = options.cancel;
    hooks.should_stop = [cancel] { return cancel && cancel->cancelled(); };
    hooks.checkpoint_interval = options.checkpoint_every;
    hooks.on_checkpoint = save_checkpoint;

    if (options.on_start) options.on_start(sim);
    RunDirectoryResult out_result;
    const RunResult result = run_simulation_with_hooks(sim, hooks, resume_progress);
    const bool complete = !result.interrupted && result.failure.empty();
    if (complete && options.on_complete) options.on_complete(sim, result);
    const double energy_end = mechanical_energy(sim);

    // what was written stays; the state is written only if it is valid
    if (result.interrupted) save_checkpoint(sim, result.progress);
    if (trajectory_file && complete && sim.state().time != last_trajectory) write_trajectories(sim.state());
    // a complete run's end, with every row written: where an extension goes on from
    if (complete && options.keep_final_checkpoint) {
        RunProgress progress = result.progress;
        progress.initial_energy = energy_start;
        write_file_atomic((out / kFinalCheckpointFile).string(),
                          checkpoint_to_text(sim, progress, timeseries.flushed_size()));
    }
    timeseries.commit();
    if (groups_file) groups_file->commit();
    if (trajectory_file) trajectory_file->commit();
    if (field_writer) field_writer->finish(sim.state().time);
    if (scene.measure.speed_histogram) {
        double mass = 0.0;
        for (double m : sim.state().mass) mass += m;
        mass = sim.state().size() ? mass / double(sim.state().size()) : 0.0;
        write_file_atomic((out / "speed_histogram.csv").string(),
                          speed_histogram_csv(speed_histogram(speeds, speed_rows ? speed_kT_sum / speed_rows : 0.0, mass)));
    }
    if (result.failure.empty()) write_final_state((out / "final_state.csv").string(), sim.state(), sim.scene().has_groups());
    if (complete) fs::remove(out / kCheckpointFile, ec);

    const Counters& counters = sim.counters();
    const double n = double(sim.state().size());
    out_result.result = result;
    out_result.counters = counters;
    out_result.particles = sim.state().size();
    out_result.threads = sim.threads();
    out_result.complete = complete;
    out_result.energy_drift = energy_drift(scene, energy_start, energy_end);
    out_result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

    JsonObject summary;
    summary.add("scene", scene.name).add("description", scene.description).add("complete", complete);
    if (result.interrupted)
        summary.add("interrupted_by", cancel && cancel->reason() == SIGTERM ? "SIGTERM" : "SIGINT")
            .add("resume", "particlebox run --resume " + out.string());
    if (!result.failure.empty()) summary.add("error", result.failure);
    summary.add("particles", static_cast<long long>(sim.state().size()))
        .add("shape", to_string(scene.particles.shape))
        .add("integrator", to_string(scene.integrator.method))
        .add("pair_search", to_string(sim.last_pair_search()))
        .add("threads", sim.threads())
        .add("tau", result.tau)
        .add("u_initial", result.u_initial)
        .add("ubar_reference", std::string(scene.run.ubar_reference == RunParams::UbarReference::Initial ? "initial"
                                           : scene.run.ubar_reference == RunParams::UbarReference::Peak ? "peak"
                                                                                                         : "value"))
        .add("u_reference", result.u_reference)
        .add("stopped_at_ubar", result.stopped_at_ubar)
        .add("t_end", result.t_end)
        .add("steps", static_cast<long long>(result.steps))
        .add("wall_seconds", out_result.wall_seconds)
        .add("stepping_seconds", result.stepping_seconds)
        .add("particle_steps_per_second",
             result.stepping_seconds > 0.0 ? n * double(result.steps) / result.stepping_seconds : 0.0)
        .add("collisions", static_cast<long long>(counters.collisions))
        .add("wall_hits", static_cast<long long>(counters.wall_hits))
        .add("max_overlap", counters.max_overlap)
        .add("fast_steps", static_cast<long long>(counters.fast_steps))
        .add("energy_drift", out_result.energy_drift);
    if (const EnergyBudget* budget = sim.energy_budget()) {
        // [measure] energy_budget: the terms at the end, since the start of the
        // run (a resume goes on with the checkpoint's sums)
        const EnergyBudgetTerms b = budget->terms(sim.state(), sim.forces());
        summary.add("budget_w_walls", b.w_walls)
            .add("budget_w_fluid", b.w_fluid)
            .add("budget_d_fluid", b.d_fluid)
            .add("budget_d_impacts", b.d_impacts)
            .add("budget_e_numerical", b.e_numerical)
            .add("budget_e_boundary", b.e_boundary)
            .add("budget_residual", b.residual);
    }
    if (columns.flow) {
        // the flow (physics.md 10.4): rates averaged from the first outflow to the end
        const OpenBoundaryState& flow = sim.open_boundaries().state();
        std::optional<double> rate, mass_rate;
        if (flow.first_outflow && result.t_end > *flow.first_outflow) {
            const double span = result.t_end - *flow.first_outflow;
            rate = double(flow.discharged) / span;
            mass_rate = flow.discharged_mass / span;
        }
        summary.add("discharged", static_cast<long long>(flow.discharged))
            .add("discharged_mass", flow.discharged_mass)
            .add("inserted", static_cast<long long>(flow.inserted))
            .add("queued", static_cast<long long>(sim.open_boundaries().queued()))
            .add("discharge_rate", rate)
            .add("discharge_mass_rate", mass_rate);
    }
    if (columns.fluid_flow) {
        // the flowing fluid (physics.md 12): the particles' response against the flow's time scale
        summary.add("stokes_number", stokes_number(scene))
            .add("particle_response_time", particle_response_time(scene))
            .add("flow_time_scale", flow_time_scale(scene))
            .add("terminal_speed", terminal_speed(scene));
    }
    if (columns.pressure || columns.temperature) {
        // [measure]: means over the rows of the second half of the run (of this
        // invocation's rows, after a resume); the first row is the start
        double p_sum = 0.0, kT_sum = 0.0;
        long count = 0;
        const double t_half = 0.5 * result.t_end;
        for (std::size_t k = 1; k < measured.size(); ++k)
            if (measured[k].first > t_half) {
                p_sum += measured[k].second.first;
                kT_sum += measured[k].second.second;
                ++count;
            }
        const std::optional<double> none;
        if (columns.pressure) summary.add("pressure_mean", count > 0 ? std::optional<double>(p_sum / count) : none);
        if (columns.temperature) summary.add("kT_mean", count > 0 ? std::optional<double>(kT_sum / count) : none);
    }
    summary.raw("parameters", scene_to_json(scene));
    write_file_atomic((out / "summary.json").string(), summary.str() + "\n");
    return out_result;
}

}  // namespace

RunDirectoryResult write_run_directory(const Scene& scene, const fs::path& dir, const RunDirectoryOptions& options) {
    return run_into(scene, std::nullopt, dir, options);
}

RunDirectoryResult resume_run_directory(SavedRun saved, const fs::path& dir, const RunDirectoryOptions& options) {
    return run_into(saved.scene, std::move(saved.checkpoint), dir, options);
}

}  // namespace pb::studies
