// The page in headless chromium (tests/web/run.sh):
//   node page_test.js SITE_DIR SCREENSHOT.png [BENCH_SECONDS]
// Loads index.html, moves the e and N sliders, waits for tau to appear,
// checks the "slower than real time" indicator, takes a screenshot and counts
// its pixels (particles in the box, the Ubar curve and the tau mark in the
// plot), then measures frames per second with 2000 particles (a benchmark
// figure, printed, not asserted).
"use strict";

const fs = require("fs");
const path = require("path");
const puppeteer = require("puppeteer-core");

const [siteArg, shotArg, benchArg] = process.argv.slice(2);
const site = path.resolve(siteArg);
const shot = path.resolve(shotArg);
const benchSeconds = Number(benchArg || 5);

let failures = 0, passed = 0;
function check(ok, what) {
  if (ok) passed++;
  else { failures++; console.log(`FAIL ${what}`); }
  return ok;
}

function pageUrl(query) { return `file://${site}/index.html?${query}`; }

async function launch(extra = []) {
  return puppeteer.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    // root in a container: no sandbox; no GPU: WebGL2 through SwiftShader
    args: ["--no-sandbox", "--headless=new", "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
           "--ignore-gpu-blocklist", "--allow-file-access-from-files", ...extra],
    defaultViewport: { width: 1140, height: 900 },
  });
}

async function open(browser, query) {
  const page = await browser.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  await page.goto(pageUrl(query));
  await page.waitForFunction(() => window.pbReady === true, { timeout: 30000 });
  return { page, errors };
}

// Moves a slider as a hand would end it: the value, then input and change.
async function moveSlider(page, id, value) {
  await page.evaluate((id, value) => {
    const input = document.getElementById(id);
    input.value = value;
    input.dispatchEvent(new Event("input", { bubbles: true }));
    input.dispatchEvent(new Event("change", { bubbles: true }));
  }, id, String(value));
}

// Pixel counts of a PNG, by region, decoded by the browser itself.
async function countPixels(browser, png, regions) {
  const page = await browser.newPage();
  const data = fs.readFileSync(png).toString("base64");
  const counts = await page.evaluate(async (data, regions) => {
    const img = new Image();
    img.src = `data:image/png;base64,${data}`;
    await img.decode();
    const canvas = document.createElement("canvas");
    canvas.width = img.width; canvas.height = img.height;
    const ctx = canvas.getContext("2d");
    ctx.drawImage(img, 0, 0);
    const near = (p, c, d) => Math.abs(p[0] - c[0]) + Math.abs(p[1] - c[1]) + Math.abs(p[2] - c[2]) <= d;
    const out = {};
    for (const [name, r] of Object.entries(regions)) {
      const px = ctx.getImageData(Math.round(r.x), Math.round(r.y), Math.round(r.width), Math.round(r.height)).data;
      let coloured = 0, curve = 0, tau = 0;
      for (let i = 0; i < px.length; i += 4) {
        const p = [px[i], px[i + 1], px[i + 2]];
        if (Math.max(...p) - Math.min(...p) > 40) coloured++;  // not white, grey or black
        if (near(p, [31, 119, 180], 60)) curve++;               // the Ubar curve's blue
        if (near(p, [214, 39, 40], 60)) tau++;                  // the tau mark's red
      }
      out[name] = { coloured, curve, tau, area: (px.length / 4) };
    }
    return out;
  }, data, regions);
  await page.close();
  return counts;
}

async function rect(page, selector) {
  return page.$eval(selector, (el) => { const r = el.getBoundingClientRect(); return { x: r.x, y: r.y, width: r.width, height: r.height }; });
}

(async () => {
  const browser = await launch();
  try {
    // 1. the friction scene; e down to 0.3 and N up to 300 by the sliders
    const { page, errors } = await open(browser, "scene=friction&speed=Infinity");
    check(await page.$eval("#scene", (s) => s.options.length) >= 20, "the scene picker lists the built-in scenes");
    await moveSlider(page, "e", 0.3);
    await moveSlider(page, "count", 300);
    const after = await page.evaluate(() => ({ n: pb.lab.count(), e: pb.lab.value("collision.restitution"),
                                               out: document.getElementById("e-out").textContent }));
    check(after.n === 300 && after.e === "0.3" && after.out === "0.30",
          `the sliders reached the scene: N = ${after.n}, e = ${after.e}, shown "${after.out}"`);
    const t0 = Date.now();
    await page.waitForFunction(() => document.getElementById("tau").textContent !== "–", { timeout: 90000 })
      .catch(() => {});
    const tau = await page.evaluate(() => ({ text: document.getElementById("tau").textContent, value: pb.lab.tau(),
                                             t: pb.lab.time(), fps: pb.stats.fps, rate: pb.stats.rate }));
    // tau of this scene, seed and slider values from `particlebox run friction --set
    // collision.restitution=0.3 --set particles.count=300`: 2.367 s (the page starts
    // again from t = 0 when N changes, so its tau is that run's, to the last bit
    // but for the generator's cos and sin: docs/web.md)
    check(Number.isFinite(tau.value) && Math.abs(tau.value - 2.367) < 0.05,
          `tau appeared: "${tau.text}" (${tau.value} s, expected about 2.367 s), t = ${tau.t} s`);
    console.log(`ok   tau = ${tau.text} after ${((Date.now() - t0) / 1000).toFixed(1)} s of wall time ` +
                `(${tau.fps.toFixed(0)} fps, ${tau.rate.toPrecision(3)} simulated s per s)`);
    // let the plots run on past tau, then pause for the picture
    await page.waitForFunction((t) => pb.lab.time() > t + 0.6, { timeout: 60000 }, tau.t).catch(() => {});
    await page.click("#play");
    await new Promise((r) => setTimeout(r, 300));
    fs.mkdirSync(path.dirname(shot), { recursive: true });
    await page.screenshot({ path: shot });
    const regions = { box: await rect(page, "#box"), ubar: await rect(page, "#ubar-plot"),
                      energy: await rect(page, "#energy-plot"), histogram: await rect(page, "#histogram") };
    const px = await countPixels(browser, shot, regions);
    // 300 disks of r = 0.02 m in a 0.8 m box drawn 616 px wide: each about
    // 745 px; at least half of the 223 000 (they may overlap the box edge a
    // little and the darkest viridis blues count as coloured anyway)
    const disk = Math.PI * Math.pow(0.02 * 616 / 0.8, 2);
    check(px.box.coloured > 0.5 * 300 * disk,
          `particles drawn: ${px.box.coloured} coloured pixels in the box, expected at least ${Math.round(0.5 * 300 * disk)}`);
    // the Ubar curve runs across the plot (about 370 px wide, 2 px thick)
    check(px.ubar.curve > 300, `the Ubar curve drawn: ${px.ubar.curve} of its blue pixels in the plot`);
    // the tau mark: a vertical red line over the plot's height (150 px, 2 px wide) and its label
    check(px.ubar.tau > 150, `tau marked: ${px.ubar.tau} red pixels in the Ubar plot`);
    check(px.energy.coloured > 300, `the energy curve drawn: ${px.energy.coloured} coloured pixels`);
    check(px.histogram.coloured > 500, `the speed histogram drawn: ${px.histogram.coloured} coloured pixels`);
    console.log(`ok   screenshot ${shot}: box ${px.box.coloured} particle pixels, Ubar plot ${px.ubar.curve} curve ` +
                `and ${px.ubar.tau} tau pixels, energy ${px.energy.coloured}, histogram ${px.histogram.coloured}`);

    // 2. slower than real time: at 0.1x the page runs 0.1 simulated s per s
    await page.select("#speed", "0.1");
    await page.click("#play");
    await page.waitForFunction(() => !document.getElementById("slow").hidden, { timeout: 5000 }).catch(() => {});
    const slow = await page.evaluate(() => ({ hidden: document.getElementById("slow").hidden,
                                              text: document.getElementById("slow").textContent, rate: pb.stats.rate }));
    check(!slow.hidden && slow.rate < 1, `"slower than real time" shown at 0.1x: hidden ${slow.hidden}, rate ${slow.rate}`);
    await page.select("#speed", "1");
    // friction at 1x: 35 particles keep up with real time on an idle machine;
    // on a loaded one frames come late and it may not, so the check is that
    // the indicator says which (shown below 0.97 simulated s per s, app.js)
    await page.select("#scene", "friction");
    await new Promise((r) => setTimeout(r, 2500));
    const real = await page.evaluate(() => ({ hidden: document.getElementById("slow").hidden, rate: pb.stats.rate }));
    check(real.hidden === !(real.rate < 0.97) && real.rate > 0.5,
          `at 1x with 35 particles: rate ${real.rate}, indicator ${real.hidden ? "hidden" : "shown"}`);
    console.log(`ok   "slower than real time" shown at 0.1x (${slow.text}); at 1x ${real.rate.toPrecision(3)} s per s, ` +
                `${real.hidden ? "not shown" : "shown"}`);

    // 3. "download this scene" writes the scene (a download in the browser)
    const client = await page.createCDPSession();
    const downloads = path.join(path.dirname(shot), "downloads-test");
    fs.rmSync(downloads, { recursive: true, force: true });
    fs.mkdirSync(downloads, { recursive: true });
    await client.send("Browser.setDownloadBehavior", { behavior: "allow", downloadPath: downloads });
    await moveSlider(page, "f", 0.25);
    await page.click("#download");
    const file = path.join(downloads, "friction.toml");
    for (let i = 0; i < 50 && !fs.existsSync(file); ++i) await new Promise((r) => setTimeout(r, 100));
    check(fs.existsSync(file) && /friction = 0\.25/.test(fs.readFileSync(file, "utf8")),
          "download this scene: friction.toml with the slider's f = 0.25");
    fs.rmSync(downloads, { recursive: true, force: true });
    check(errors.length === 0, `no errors in the page: ${errors.join("; ")}`);
    await page.close();

  } finally {
    await browser.close();
  }
  // 4. the benchmark: 2000 particles of the gas scene (area fraction 0.1),
  //    real time asked for; frames counted by requestAnimationFrame. Headless
  //    chromium paces frames by a synthetic 60 Hz clock, and on a loaded
  //    machine a late frame costs it whole periods; without that cap
  //    (--disable-frame-rate-limit) the count is how many frames the page can
  //    make in a second, which is what decides whether a 60 Hz display is kept.
  const width = Math.sqrt((2000 * Math.PI * 0.02 * 0.02) / 0.1);
  for (const [flags, runs] of [[[], ["0.001"]], [["--disable-gpu-vsync", "--disable-frame-rate-limit"], ["0.0001", "0.001"]]]) {
    const browser = await launch(flags);
    try {
      for (const dt of runs) {
        const sets = [`particles.count=2000`, `box.width=${width}`, `box.height=${width}`, `integrator.dt=${dt}`]
          .map((s) => `set=${encodeURIComponent(s)}`).join("&");
        const bench = await open(browser, `scene=gas&speed=1&${sets}`);
        await new Promise((r) => setTimeout(r, 1500));
        const result = await bench.page.evaluate((seconds) => new Promise((resolve) => {
          let frames = 0, start = 0, sim0 = pb.lab.time();
          function tick(now) {
            if (!start) start = now;
            else frames++;
            if (now - start < seconds * 1000) requestAnimationFrame(tick);
            else resolve({ fps: (1000 * frames) / (now - start), rate: (pb.lab.time() - sim0) / ((now - start) / 1000),
                           n: pb.lab.count(), slow: !document.getElementById("slow").hidden, webgl: pb.webgl, software: pb.software,
                           ms: pb.stats.ms, shown: pb.stats.rate });
          }
          requestAnimationFrame(tick);
        }), benchSeconds);
        check(result.n === 2000, `the benchmark has ${result.n} particles`);
        const ms = result.ms;
        console.log(`bench${flags.length ? " (no frame-rate limit)" : " (60 Hz frame clock)"}: ${result.n} particles ` +
                    `(gas, dt = ${dt} s, ${result.webgl ? "WebGL2" : result.software ? "pixels into a 2D canvas: the GL is software" : "2D canvas"}), ` +
                    `${result.fps.toFixed(1)} fps over ${benchSeconds} s, ${result.rate.toPrecision(3)} simulated s per ` +
                    `wall s, "slower than real time" ${result.slow ? "shown" : "not shown"}; a frame's own work: ` +
                    `stepping ${ms.step.toFixed(1)} ms, drawing ${ms.draw.toFixed(1)} ms, plots ${ms.plots.toFixed(1)} ms ` +
                    `(every 100 ms)`);
        // the page's own figure of the last whole second against its indicator
        check(result.slow === result.shown < 0.97,
              `the indicator (${result.slow ? "shown" : "hidden"}) agrees with the page's rate (${result.shown})`);
        await bench.page.close();
      }
    } finally {
      await browser.close();
    }
  }
  console.log(`page_test: ${passed} passed, ${failures} failed`);
  process.exit(failures ? 1 : 0);
})().catch((e) => { console.log(`FAIL ${e.stack || e}`); process.exit(1); });
