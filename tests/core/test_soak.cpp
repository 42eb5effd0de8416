// Soak: random scenes drawn from the whole valid parameter space, extremes
// included, stepped for a budget of particle-steps; after every step nothing
// is NaN, nothing is outside its box, and without gravity or fluid the
// kinetic energy never rises. Skipped in the default suite; ctest runs it as
// the `soak` test (label soak) with PB_SOAK_PARTICLE_STEPS (default 1e7).
#include "core/scene_file.hpp"
#include "core/simulation.hpp"
#include "core/metrics.hpp"
#include "core/rng.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace {

std::string pick(pb::Rng& rng, std::initializer_list<const char*> options) {
    const auto k = static_cast<std::size_t>(rng.uniform() * options.size());
    return *(options.begin() + std::min(k, options.size() - 1));
}

// log-uniform in [lo, hi]
double log_uniform(pb::Rng& rng, double lo, double hi) { return lo * std::pow(hi / lo, rng.uniform()); }

std::vector<std::string> random_scene(pb::Rng& rng) {
    std::vector<std::string> o;
    auto set = [&](const std::string& key, double v) {
        std::ostringstream s;
        s.precision(17);
        s << key << "=" << v;
        o.push_back(s.str());
    };
    const double e_choices[] = {0.0, 1.0, rng.uniform()};
    set("collision.restitution", e_choices[static_cast<int>(rng.uniform() * 3) % 3]);
    set("collision.wall_restitution", rng.uniform() < 0.3 ? 1.0 : rng.uniform());
    set("collision.friction", rng.uniform() < 0.3 ? 0.0 : log_uniform(rng, 0.01, 10.0));
    set("collision.wall_friction", rng.uniform() < 0.3 ? 0.0 : log_uniform(rng, 0.01, 10.0));
    set("particles.count", std::floor(log_uniform(rng, 1.0, 400.0)));
    set("particles.max_speed", log_uniform(rng, 1e-3, 100.0));
    set("particles.max_omega", log_uniform(rng, 1e-3, 100.0));
    set("particles.seed", std::floor(rng.uniform() * 1e6));
    if (rng.uniform() < 0.4) {
        set("particles.radius_min", 0.002);
        set("particles.radius_max", 0.02);
    }
    o.push_back("particles.layout=\"" + pick(rng, {"grid", "random"}) + "\"");
    o.push_back("particles.shape=\"" + pick(rng, {"sphere", "disk"}) + "\"");
    o.push_back("box.boundary=\"" + pick(rng, {"walls", "walls", "periodic"}) + "\"");
    o.push_back("integrator.method=\"" + pick(rng, {"euler", "symplectic-euler", "velocity-verlet"}) + "\"");
    set("integrator.dt", log_uniform(rng, 1e-6, 1e-2));
    if (rng.uniform() < 0.4) o.push_back("forces.gravity=[0," + std::to_string(-log_uniform(rng, 1e-3, 30.0)) + "]");
    if (rng.uniform() < 0.4) {
        o.push_back("fluid.preset=\"" + pick(rng, {"air", "water", "glycerol", "molasses"}) + "\"");
        o.push_back("fluid.drag=\"" + pick(rng, {"quadratic", "schiller-naumann"}) + "\"");
        if (rng.uniform() < 0.5) o.push_back("fluid.buoyancy=true");
        if (rng.uniform() < 0.5) o.push_back("fluid.added_mass=true");
        if (rng.uniform() < 0.5) o.push_back("fluid.lift=\"magnus\"");
        if (rng.uniform() < 0.5) o.push_back("fluid.spin_drag=true");
    }
    return o;
}

}  // namespace

TEST_CASE("soak: random valid scenes never go NaN, leave the box or gain energy without work" *
          doctest::skip()) {
    const char* budget_env = std::getenv("PB_SOAK_PARTICLE_STEPS");
    const double budget = budget_env ? std::atof(budget_env) : 1e7;
    pb::Rng rng(20261213);
    double done = 0.0;
    int scenes = 0, refused = 0;
    while (done < budget) {
        const auto overrides = random_scene(rng);
        std::string where;
        for (const auto& o : overrides) where += o + " ";
        pb::Scene scene;
        try {
            scene = pb::load_scene("friction", overrides);
        } catch (const pb::SceneError&) {
            ++refused;  // e.g. does not fit: a clear refusal is fine
            continue;
        }
        std::unique_ptr<pb::Simulation> sim;
        try {
            sim = std::make_unique<pb::Simulation>(scene);
        } catch (const pb::SceneError&) {
            ++refused;
            continue;
        }
        ++scenes;
        const bool no_work = scene.forces.gravity.squaredNorm() == 0.0;
        const double W = scene.box.width, H = scene.box.height;
        double ke = pb::kinetic_energy(sim->state()).total();
        const int steps = 400;
        for (int k = 0; k < steps; ++k) {
            sim->step();
            const pb::State& s = sim->state();
            for (std::size_t i = 0; i < s.size(); ++i) {
                const auto& x = s.position[i];
                const bool finite = std::isfinite(x.x() + x.y() + s.velocity[i].x() + s.velocity[i].y() + s.omega[i]);
                const bool inside = x.x() >= 0.0 && x.y() >= 0.0 && x.x() <= W && x.y() <= H;
                if (!finite || !inside) FAIL_CHECK("particle ", i, " finite=", finite, " inside=", inside, " in ", where);
                if (!finite || !inside) return;
            }
            const double ke_now = pb::kinetic_energy(s).total();
            // no work from outside: only contacts and drag act, and both dissipate
            if (no_work && ke_now > ke * (1.0 + 1e-9) + 1e-300) {
                FAIL_CHECK("kinetic energy rose ", ke, " -> ", ke_now, " at step ", k, " in ", where);
                return;
            }
            ke = ke_now;
        }
        done += double(steps) * double(sim->state().size()) * scene.integrator.substeps;
    }
    MESSAGE("soak: ", scenes, " scenes, ", refused, " refused, ", done, " particle-steps");
    CHECK(scenes > 0);
}
