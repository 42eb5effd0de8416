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
// can run. run.stop_at_ubar = 0: both run to t_max, so the stepping path ends
// there too. Three kinds (docs/web.md, "Bit for bit"):
//
// "scene": the same bits from the scene itself: nothing in them calls a libm
//   function whose last bit differs between glibc and Emscripten's musl.
// "start": from the same initial state. The generator draws velocity
//   directions through cos and sin, which differ in the last bit for about 3 %
//   of arguments, so these start the native and the WASM run from the native
//   initial state (written as [[particle]] entries); from there every step is
//   the same bits: e and f, gravity and resting contacts, drag and buoyancy
//   with exp(), lift, periodic boxes, moving walls, Lees-Edwards images, the
//   event-driven stepper.
// "close": even from the same start, each step calls sin (a vibrating floor),
//   sin and cos (a Taylor-Green flow) or pow (Schiller-Naumann drag), so the
//   runs part in the last bits; the test bounds the difference instead.
const cases = [
  ["scene", "bounce", ["run.t_max=0.5"]],
  ["scene", "silo", ["run.t_max=0.2"]],
  ["scene", "hopper", ["run.t_max=0.2"]],
  ["scene", "bidisperse", ["run.t_max=0.2"]],
  ["start", "friction", ["run.t_max=3"]],
  ["start", "friction", ["run.t_max=3", "collision.restitution=0.3", "particles.count=300"]],  // reaches tau
  ["start", "friction", ["run.t_max=1", "particles.seed=7", "collision.restitution=0.5", "particles.count=200"]],
  ["start", "restitution", ["run.t_max=1"]],
  ["start", "report-original", ["run.t_max=0.5"]],
  ["start", "passive-forces", ["run.t_max=1"]],
  ["start", "fluid", ["run.t_max=1", "fluid.preset=water"]],
  ["start", "haff", ["run.t_max=0.5", "particles.count=300"]],
  ["start", "gas", ["run.t_max=0.3"]],
  ["start", "pile", ["run.t_max=0.2", "particles.count=300"]],
  ["start", "couette", ["run.t_max=0.2"]],
  ["start", "simple-shear", ["run.t_max=0.2"]],
  ["close", "vibrated-bed", ["run.t_max=0.2"]],
  ["close", "taylor-green", ["run.t_max=0.5"]],
  ["close", "channel", ["run.t_max=0.3"]],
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

// A scene.toml with the particles of a final_state.csv as [[particle]]
// entries (every value printed with 17 digits, so read back exactly).
function withParticles(toml, csv) {
  const rows = csv.trim().split("\n").slice(1);
  let out = toml;
  for (const row of rows) {
    const [, x, y, vx, vy, angle, omega, radius, mass] = row.split(",");
    out += `\n[[particle]]\nx = ${x}\ny = ${y}\nvx = ${vx}\nvy = ${vy}\nangle = ${angle}\n` +
           `omega = ${omega}\nradius = ${radius}\nmass = ${mass}\n`;
  }
  return out;
}

// The largest difference between two final_state.csv texts, per column
// relative to that column's largest magnitude (Infinity if they do not match
// row for row).
function largestDifference(a, b) {
  const ra = a.trim().split("\n").slice(1).map((r) => r.split(",").map(Number));
  const rb = b.trim().split("\n").slice(1).map((r) => r.split(",").map(Number));
  if (ra.length !== rb.length) return Infinity;
  let worst = 0;
  for (let c = 1; c < (ra[0] || []).length; ++c) {
    const scale = Math.max(...ra.map((r) => Math.abs(r[c]))) || 1;
    for (let i = 0; i < ra.length; ++i) {
      if (ra[i][0] !== rb[i][0]) return Infinity;
      worst = Math.max(worst, Math.abs(ra[i][c] - rb[i][c]) / scale);
    }
  }
  return worst;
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
  cases.forEach(([kind, scene, given], k) => {
    const overrides = [...given, "run.stop_at_ubar=0"];
    const label = `${scene} ${given.join(" ")}`;
    const out = path.join(work, `case${k}`);
    // the scene itself, or its native initial state as [[particle]] entries
    let source = scene, sourceOverrides = overrides;
    if (kind !== "scene") {
      const start = path.join(work, `case${k}-start`);
      runNative(scene, [...overrides, "run.t_max=0.00001"], start);
      source = withParticles(fs.readFileSync(path.join(start, "scene.toml"), "utf8"),
                             fs.readFileSync(path.join(start, "final_state.csv"), "utf8"));
      sourceOverrides = given.filter((o) => o.startsWith("run.t_max="));
      fs.writeFileSync(path.join(work, `case${k}.toml`), source);
    }
    const t0 = Date.now();
    runNative(kind === "scene" ? scene : path.join(work, `case${k}.toml`), sourceOverrides, out);
    const nativeMs = Date.now() - t0;
    const nativeState = fs.readFileSync(path.join(out, "final_state.csv"), "utf8");
    const nativeRows = fs.readFileSync(path.join(out, "timeseries.csv"), "utf8").split("\n").slice(1)
      .filter(Boolean).map((row) => row.split(",").slice(0, 10).join(","));
    const nativeTau = JSON.parse(fs.readFileSync(path.join(out, "summary.json"), "utf8")).tau;
    if (nativeTau !== null) tausReached++;

    const lab = new M.Lab();
    const error = lab.load(source, sourceOverrides.join("\n"));
    check(error === "", `${label}: load: ${error}`);
    const t1 = Date.now();
    const failure = lab.run();
    const wasmMs = Date.now() - t1;
    check(failure === "", `${label}: the run failed: ${failure}`);
    const wasmState = lab.finalStateCsv();
    const wasmRows = lab.timeseries().split("\n").filter(Boolean);
    let note = "";
    if (kind === "close") {
      const d = largestDifference(nativeState, wasmState);
      // measured: 1e-13 of the largest value of a column after these short
      // runs; a wrong force or a missed collision moves values by far more
      check(d < 1e-9, `${label}: the runs part by ${d} of a column's scale (bound 1e-9)`);
      check(wasmRows.length === nativeRows.length, `${label}: ${wasmRows.length} timeseries rows, native ${nativeRows.length}`);
      note = `, largest difference ${d.toExponential(1)} of a column's scale`;
    } else {
      check(wasmState === nativeState, `${label}: final_state.csv differs at ${firstDifference(nativeState, wasmState)}`);
      check(wasmRows.join("\n") === nativeRows.join("\n"),
            `${label}: timeseries.csv differs at ${firstDifference(nativeRows.join("\n"), wasmRows.join("\n"))}`);
      const wasmTau = JSON.parse(lab.runTau());
      check(wasmTau === nativeTau, `${label}: tau native ${nativeTau}, wasm ${wasmTau}`);
      // the page's path: the same scene stepped as the page steps it
      const page = new M.Lab();
      page.load(source, sourceOverrides.join("\n"));
      while (page.step(1000) > 0) {}
      check(page.finalStateCsv() === nativeState,
            `${label}: stepped as the page steps, final_state.csv differs at ${firstDifference(nativeState, page.finalStateCsv())}`);
      const tauStepped = Number.isFinite(page.tau()) ? page.tau() : null;
      check(tauStepped === nativeTau, `${label}: tau stepped ${tauStepped}, native ${nativeTau}`);
      page.delete();
      note = ", bit for bit";
    }
    console.log(`${failures ? "...." : "ok  "} [${kind}] ${label}: N = ${lab.count()}, ${wasmRows.length} rows, ` +
                `tau ${nativeTau}${note} (native ${nativeMs} ms, wasm ${wasmMs} ms)`);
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
