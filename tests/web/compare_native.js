// The WASM core against the native binary, bit for bit (tests/web/run.sh).
//   node compare_native.js SITE_DIR PARTICLEBOX_BIN WORK_DIR
// For each case: `particlebox run SCENE --set ...` natively, and the same
// scene and overrides in WebAssembly, through the run loop (Lab.run) and
// through the page's own stepping (Lab.step); final_state.csv must be the
// same bytes, every timeseries.csv row the same text in its first ten
// columns, tau the same double. Then "download this scene": the page's TOML
// after slider changes must be accepted by `particlebox run` and read back
// by the page as the same scene.
"use strict";

const fs = require("fs");
const path = require("path");
const { execFileSync } = require("child_process");

const [site, bin, work] = process.argv.slice(2).map((p) => path.resolve(p));
const createParticlebox = require(path.join(site, "particlebox.js"));

// Short runs of scenes that between them reach every part of a step the page
// can run: e and f, gravity and resting contacts, drag and buoyancy (exp,
// expm1), Schiller-Naumann drag (pow), lift, vibrating floors (sin), a
// Taylor-Green flow (sin and cos at every particle and step), periodic boxes,
// moving walls, Lees-Edwards images, initial states drawn with sin, cos and
// log (the generator, Box-Muller). run.stop_at_ubar = 0: both run to t_max,
// so the stepping path ends there too. Every case must give the native bits
// from the scene itself: core/ calls no C-library function whose last bit
// could differ between glibc and Emscripten's musl, only core/det_math
// (docs/web.md, "Bit for bit").
const cases = [
  ["bounce", ["run.t_max=0.5"]],
  ["silo", ["run.t_max=0.2"]],
  ["hopper", ["run.t_max=0.2"]],
  ["bidisperse", ["run.t_max=0.2"]],
  ["friction", ["run.t_max=3"]],
  ["friction", ["run.t_max=3", "collision.restitution=0.3", "particles.count=300"]],  // reaches tau
  ["friction", ["run.t_max=1", "particles.seed=7", "collision.restitution=0.5", "particles.count=200"]],
  ["restitution", ["run.t_max=1"]],
  ["report-original", ["run.t_max=0.5"]],
  ["passive-forces", ["run.t_max=1"]],
  ["fluid", ["run.t_max=1", "fluid.preset=water"]],
  ["haff", ["run.t_max=0.5", "particles.count=300"]],
  ["gas", ["run.t_max=0.3"]],
  ["pile", ["run.t_max=0.2", "particles.count=300"]],
  ["couette", ["run.t_max=0.2"]],
  ["simple-shear", ["run.t_max=0.2"]],
  ["vibrated-bed", ["run.t_max=0.2"]],
  ["taylor-green", ["run.t_max=0.5"]],
  ["channel", ["run.t_max=0.3"]],
];

let failures = 0, passed = 0, tausReached = 0;
function check(ok, what) {
  if (ok) { passed++; return; }
  failures++;
  console.log(`FAIL ${what}`);
}

function firstDifference(a, b) {
  const la = a.split("\n"), lb = b.split("\n");
  for (let i = 0; i < Math.max(la.length, lb.length); ++i)
    if (la[i] !== lb[i]) return `line ${i + 1}:\n  native ${la[i]}\n  wasm   ${lb[i]}`;
  return "";
}

function runNative(scene, overrides, out) {
  const args = ["run", scene, "--out", out, "--force", "--quiet"];
  for (const o of overrides) args.push("--set", o);
  execFileSync(bin, args, { stdio: ["ignore", "inherit", "inherit"] });
}

createParticlebox().then((M) => {
  try {
    compare(M);
  } catch (e) {  // (Emscripten's own handler would print its whole script)
    console.log(`FAIL ${e.stack || e}`);
    process.exit(1);
  }
});

function compare(M) {
  fs.mkdirSync(work, { recursive: true });
  cases.forEach(([scene, given], k) => {
    const overrides = [...given, "run.stop_at_ubar=0"];
    const label = `${scene} ${given.join(" ")}`;
    const out = path.join(work, `case${k}`);
    const t0 = Date.now();
    runNative(scene, overrides, out);
    const nativeMs = Date.now() - t0;
    const nativeState = fs.readFileSync(path.join(out, "final_state.csv"), "utf8");
    const nativeRows = fs.readFileSync(path.join(out, "timeseries.csv"), "utf8").split("\n").slice(1)
      .filter(Boolean).map((row) => row.split(",").slice(0, 10).join(","));
    const nativeTau = JSON.parse(fs.readFileSync(path.join(out, "summary.json"), "utf8")).tau;
    if (nativeTau !== null) tausReached++;

    const lab = new M.Lab();
    const error = lab.load(scene, overrides.join("\n"));
    check(error === "", `${label}: load: ${error}`);
    const t1 = Date.now();
    const failure = lab.run();
    const wasmMs = Date.now() - t1;
    check(failure === "", `${label}: the run failed: ${failure}`);
    const wasmState = lab.finalStateCsv();
    const wasmRows = lab.timeseries().split("\n").filter(Boolean);
    check(wasmState === nativeState, `${label}: final_state.csv differs at ${firstDifference(nativeState, wasmState)}`);
    check(wasmRows.join("\n") === nativeRows.join("\n"),
          `${label}: timeseries.csv differs at ${firstDifference(nativeRows.join("\n"), wasmRows.join("\n"))}`);
    const wasmTau = JSON.parse(lab.runTau());
    check(wasmTau === nativeTau, `${label}: tau native ${nativeTau}, wasm ${wasmTau}`);
    // the page's path: the same scene stepped as the page steps it
    const page = new M.Lab();
    page.load(scene, overrides.join("\n"));
    while (page.step(1000) > 0) {}
    check(page.finalStateCsv() === nativeState,
          `${label}: stepped as the page steps, final_state.csv differs at ${firstDifference(nativeState, page.finalStateCsv())}`);
    const tauStepped = Number.isFinite(page.tau()) ? page.tau() : null;
    check(tauStepped === nativeTau, `${label}: tau stepped ${tauStepped}, native ${nativeTau}`);
    page.delete();
    console.log(`${failures ? "...." : "ok  "} ${label}: N = ${lab.count()}, ${wasmRows.length} rows, ` +
                `tau ${nativeTau}, bit for bit (native ${nativeMs} ms, wasm ${wasmMs} ms)`);
    lab.delete();
  });

  check(tausReached > 0, "no case reached tau: the tau comparison compared nothing");

  // "download this scene": sliders moved, the TOML written, the native
  // binary runs it, and the page reads it back as the same scene
  const lab = new M.Lab();
  lab.load("friction", "");
  for (const s of ["collision.restitution=0.55", "collision.friction=0.25", "fluid.density=1.2",
                   "forces.gravity=[0,-0.5]", "integrator.dt=0.0002", "particles.count=60"])
    check(lab.set(s) === "", `set ${s}: ${lab.set(s)}`);
  lab.reset();
  lab.step(10);
  const toml = lab.sceneToml();
  const file = path.join(work, "downloaded.toml");
  fs.writeFileSync(file, toml);
  const out = path.join(work, "downloaded");
  let exit = 0;
  try {
    execFileSync(bin, ["run", file, "--tmax", "0.05", "--out", out, "--force", "--quiet"], { stdio: "inherit" });
  } catch (e) {
    exit = e.status;
  }
  check(exit === 0, `particlebox run on the downloaded scene exited ${exit}`);
  check(fs.readFileSync(path.join(out, "scene.toml"), "utf8").includes("restitution = 0.55"),
        "the downloaded scene's restitution did not reach the native run");
  const back = new M.Lab();
  check(back.load(toml, "") === "", "the page cannot read its own downloaded scene");
  check(back.sceneToml() === toml, "the downloaded scene does not read back as the same scene");
  // the native writer of the same scene: the same text
  const nativeOut = path.join(work, "downloaded-native");
  execFileSync(bin, ["run", file, "--out", nativeOut, "--force", "--quiet", "--tmax", "0.01"], { stdio: "inherit" });
  const nativeToml = fs.readFileSync(path.join(nativeOut, "scene.toml"), "utf8");
  check(nativeToml.replace(/^t_max = .*$/m, "") === toml.replace(/^t_max = .*$/m, ""),
        `the native scene.toml of the downloaded scene differs: ${firstDifference(nativeToml, toml)}`);
  console.log(`ok   download this scene: particlebox run accepts it (exit ${exit})`);
  // a refused slider value: the scene's one-line message
  const refused = lab.set("collision.restitution=1.5");
  check(/collision\.restitution/.test(refused) && /accepted/.test(refused), `a bad value's message: ${refused}`);

  console.log(`compare_native: ${passed} passed, ${failures} failed`);
  process.exit(failures ? 1 : 0);
}
