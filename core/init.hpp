// The state at t = 0 from a scene: explicit [[particle]] entries, or generated
// radii, positions (grid or random) and velocities (uniform or Maxwellian).
#pragma once

#include "scene.hpp"
#include "state.hpp"

namespace pb {

// Throws SceneError when the particles do not fit (one line, what would fit).
State make_initial_state(const Scene& scene);

// Mass of a particle of radius r and density rho for the scene's shape.
double particle_mass(const Scene& scene, double radius, double density);

// The most particles of radius r that the grid layout places in the box.
long grid_capacity(const Scene& scene, double radius);

}  // namespace pb
