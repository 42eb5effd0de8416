"""particlebox: particles colliding in a fluid-filled box, from Python.

    import particlebox as pb
    scene = pb.load_scene("friction", {"collision.restitution": 0.9})
    sim = pb.Simulation(scene)        # or pb.Simulation("friction")
    sim.step(100)                     # the GIL is released; Ctrl-C raises KeyboardInterrupt
    sim.run(t=10.0)                   # to t; sim.run() runs as `particlebox run` does
    sim.time, sim.count, sim.tau, sim.ubar, sim.kinetic_energy
    sim.positions                     # (N, 2) read-only NumPy view of the state, no copy
    sim.set_velocities(v)             # setters validate
    img = sim.render(640, 480)        # (H, W, 3) uint8, off-screen
    summary = pb.run("friction", out="out/x", overrides={"particles.seed": 2})
    rows = pb.sweep("friction", vary={"collision.restitution": [0.6, 0.9]}, seeds=4, jobs=2)

Scene keys and their values are those of scene files and `--set`
(assets/scenes/README.md); bad input raises SceneError (a ValueError) with
the command line's one-line message.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import warnings
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Union

from ._core import Scene, SceneError, Simulation, SimulationError  # noqa: F401
from . import _core

for _cls in (Scene, SceneError, Simulation, SimulationError):
    _cls.__module__ = __name__  # shown as particlebox.SceneError, not particlebox._core.SceneError

__all__ = [
    "Scene", "SceneError", "Simulation", "SimulationError",
    "load_scene", "scenes", "run", "sweep", "tradeoff", "override_text",
]

SceneLike = Union[str, "os.PathLike[str]", Scene]


def override_text(key: str, value: Any) -> str:
    """`key=value` as --set takes it: numbers exactly (repr round-trips),
    booleans as true/false, sequences as [a,b], strings as they are."""
    return f"{key}={_value_text(value)}"


def _value_text(value: Any) -> str:
    if isinstance(value, bool) or type(value).__name__ == "bool_":
        return "true" if value else "false"
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple)) or (hasattr(value, "tolist") and getattr(value, "ndim", 0) > 0):
        items = value.tolist() if hasattr(value, "tolist") else value
        return "[" + ",".join(_value_text(v) for v in items) + "]"
    if hasattr(value, "item"):  # a NumPy scalar
        value = value.item()
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, int):
        return str(value)
    raise TypeError(f"override value for a scene key: expected a number, bool, string or list, got {type(value).__name__}")


def _overrides(overrides: Optional[Mapping[str, Any]]) -> List[str]:
    if overrides is None:
        return []
    if not isinstance(overrides, Mapping):
        raise TypeError("overrides: expected a dict of scene keys to values, e.g. {'collision.restitution': 0.9}")
    return [override_text(k, v) for k, v in overrides.items()]


def load_scene(name_or_path: Union[str, "os.PathLike[str]"], overrides: Optional[Mapping[str, Any]] = None) -> Scene:
    """A scene: a built-in name ("friction") or a .toml path, then
    `overrides` ({"collision.restitution": 0.9}) applied as --set applies them,
    then validated. Raises SceneError (a ValueError) with one line naming the
    file or key, what was wrong and what is accepted."""
    return _core._load_scene(os.fspath(name_or_path), _overrides(overrides))


def scenes() -> List[str]:
    """The names of the built-in scenes."""
    return list(_core._builtin_scenes())


def _scene(scene: SceneLike, overrides: Optional[Mapping[str, Any]]) -> Scene:
    if isinstance(scene, Scene):
        if overrides:
            raise TypeError("overrides apply to a scene name or path; this Scene is already loaded")
        return scene
    return load_scene(scene, overrides)


def run(scene: SceneLike, out: Optional[Union[str, "os.PathLike[str]"]] = None,
        overrides: Optional[Mapping[str, Any]] = None, *, threads: Optional[int] = None,
        force: bool = False, checkpoint_every: float = 0.0) -> Dict[str, Any]:
    """`particlebox run`: the run directory `out` (default out/<scene name>)
    with timeseries.csv, final_state.csv, summary.json and scene.toml, the
    same bytes as the command line writes. Returns summary.json as a dict.

    out must be missing or empty unless force=True (--force). threads: for
    the particle loops (default all cores; the result is the same with any).
    Ctrl-C raises KeyboardInterrupt after the run checkpointed (continue it
    with `particlebox run --resume OUT`). Raises SimulationError if the state
    became invalid."""
    sc = _scene(scene, overrides)
    done = _core._run(sc, "" if out is None else os.fspath(out), 0 if threads is None else int(threads),
                      float(checkpoint_every), bool(force))
    if done["failure"]:
        raise SimulationError(f"the run failed: {done['failure']}; outputs up to the previous interval are in "
                              f"{done['out']}/")
    if done["fast_steps"] > 0:
        warnings.warn(f"in {done['fast_steps']} steps a particle moved more than the smallest radius "
                      "(collisions may be missed); use a smaller integrator.dt", RuntimeWarning, stacklevel=2)
    with open(os.path.join(done["out"], "summary.json"), encoding="utf-8") as f:
        return json.load(f)


def _axis(key: str, values: Union[str, Iterable[Any]]) -> str:
    if isinstance(values, str):  # START:STOP:STEP or V1,V2 as --vary takes them
        return f"{key}={values}"
    texts = [_value_text(v) for v in values]
    return f"{key}={','.join(texts)}"


def sweep(scene: Union[str, "os.PathLike[str]"], vary: Optional[Mapping[str, Union[str, Sequence[Any]]]] = None,
          seeds: int = 1, jobs: Optional[int] = None, *, overrides: Optional[Mapping[str, Any]] = None,
          tmax: Optional[float] = None, out: Optional[Union[str, "os.PathLike[str]"]] = None) -> List[Dict[str, Any]]:
    """`particlebox sweep`: every combination of the `vary` values ({key: [v1,
    v2]} or {key: "start:stop:step"}; "k1+k2" links keys) times seeds 1..K
    (particles.seed), run `jobs` at a time on threads with the GIL released.

    Returns one dict per run in run order, the columns of runs.csv: run, one
    per varied key, seed, tau (None if not reached), t_end, steps,
    wall_seconds, complete. pandas.DataFrame(rows) makes the table. With out=
    the runs go to OUT/runs/<id>/ and OUT/runs.csv, OUT/tau.csv are written
    (finished runs there are kept, as --resume). Ctrl-C raises
    KeyboardInterrupt after the runs in flight stopped."""
    axes = [_axis(k, v) for k, v in (vary or {}).items()]
    return list(_core._sweep(os.fspath(scene), axes, int(seeds), 0 if jobs is None else int(jobs),
                             _overrides(overrides), "" if tmax is None else _value_text(tmax),
                             "" if out is None else os.fspath(out)))


def _csv_value(text: str) -> Any:
    if text == "":
        return None
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def tradeoff(scene: SceneLike, overrides: Optional[Mapping[str, Any]] = None, *, seeds: int = 4,
             dts: Sequence[float] = (), methods: Sequence[str] = (), iterations: Sequence[int] = (),
             jobs: Optional[int] = None, budget: float = 40.0, reference: str = "auto",
             reference_seeds: int = 0) -> List[Dict[str, Any]]:
    """`particlebox tradeoff`: accuracy against cost over a ladder of
    integrator settings (docs/accuracy.md). Returns one dict per row of
    tradeoff.csv (the settings, then the reference), plus "recommended": the
    smallest tolerance (0.01, 0.05) for which that row is the cheapest setting
    resolved within it, else None."""
    sc = _scene(scene, overrides)
    done = _core._tradeoff(sc, int(seeds), [float(d) for d in dts], [str(m) for m in methods],
                           [int(i) for i in iterations], 0 if jobs is None else int(jobs), float(budget),
                           str(reference), int(reference_seeds))
    rows = [{k: _csv_value(v) for k, v in r.items()} for r in csv.DictReader(io.StringIO(done["csv"]))]
    for r in rows:
        r["recommended"] = None
    for rec in sorted(done["recommendations"], key=lambda x: -x["tolerance"]):
        if rec["within"] >= 0:
            rows[rec["within"]]["recommended"] = rec["tolerance"]
    return rows
