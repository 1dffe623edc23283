// The web viewer in headless Chromium, on WebGPU and on WebGL2 (SwiftShader): the page's
// title, its console, the compute shader's samples against the CPU, the golden scenes (written to OUT for tests/it/web.rs, which compares
// them with the native lavapipe pictures by FLIP), a drag that turns the view, a key edit
// that rebuilds the curve, a bad key that shows the error line and keeps the last curve, a
// bad address, and the exported fig.html opened from file:// with the network off.
//
//   node web/tests/run.mjs OUT [FIG.html]
import fs from "node:fs";
import path from "node:path";
import { serve, launch, open, frames } from "./browser.mjs";

const [out, fig] = process.argv.slice(2);
if (!out) throw new Error("usage: node web/tests/run.mjs OUT [FIG.html]");
fs.mkdirSync(out, { recursive: true });
const dist = path.resolve(path.dirname(new URL(import.meta.url).pathname), "../dist");
const server = await serve(dist);
const browser = await launch();
const failures = [];
const check = (ok, what) => {
  process.stdout.write(`${ok ? "ok  " : "FAIL"} ${what}\n`);
  if (!ok) failures.push(what);
};
/// The console messages of ours that are errors or warnings (Chromium's own GPU notes about
/// SwiftShader and its slow read-backs are not ours).
const ours = (console) => console.filter((m) => ["error", "warn", "warning", "pageerror"].includes(m.type)
  && !/SwiftShader|swiftshader|GPU stall|GroupMarkerNotSet|Automatic fallback to software WebGL/.test(m.text));
/// Mean absolute difference of two same-sized screenshots (PNG buffers), over RGB.
async function diff(page, a, b) {
  return page.evaluate(async (a, b) => {
    const load = async (b64) => { const i = new Image(); i.src = "data:image/png;base64," + b64; await i.decode(); return i; };
    const [ia, ib] = [await load(a), await load(b)];
    const c = new OffscreenCanvas(ia.width, ia.height);
    const x = c.getContext("2d", { willReadFrequently: true });
    x.drawImage(ia, 0, 0); const da = x.getImageData(0, 0, ia.width, ia.height).data;
    x.drawImage(ib, 0, 0); const db = x.getImageData(0, 0, ia.width, ia.height).data;
    let s = 0;
    for (let i = 0; i < da.length; i += 4) s += Math.abs(da[i] - db[i]) + Math.abs(da[i + 1] - db[i + 1]) + Math.abs(da[i + 2] - db[i + 2]);
    return s / (da.length / 4) / 3;
  }, a.toString("base64"), b.toString("base64"));
}
const shot = async (page, clip) => page.screenshot(clip ? { clip } : {});
const results = {};

for (const backend of ["webgpu", "webgl2"]) {
  // the golden scenes, picture alone
  for (const scene of ["squad-sphere", "msquad-hyperbolic", "bezier-desitter"]) {
    const t0 = Date.now();
    const { page, title, console } = await open(browser, `${server.url}/index.html?scene=${scene}&backend=${backend}&panel=off&size=512x384`, { width: 512, height: 384 });
    check(title.startsWith(`ready ${backend}`), `${backend} ${scene}: title '${title}'`);
    results[`${scene}-${backend}-first-frame-ms`] = Date.now() - t0;
    if (title.startsWith("ready")) {
      await frames(page, 3);
      fs.writeFileSync(path.join(out, `${scene}-${backend}.png`), await shot(page));
    }
    check(ours(console).length === 0, `${backend} ${scene}: no console errors or warnings of ours ${JSON.stringify(ours(console))}`);
    await page.close();
  }
  // drag, key edit, bad key, with the panel
  {
    const { page, title, console } = await open(browser, `${server.url}/index.html?scene=squad-sphere&backend=${backend}&size=800x500`, { width: 800, height: 500 });
    check(title.startsWith("ready"), `${backend} panel page: title '${title}'`);
    await frames(page, 2);
    const view = { x: 300, y: 0, width: 500, height: 500 };
    const before = await shot(page, view);
    await page.mouse.move(550, 250);
    await page.mouse.down();
    for (let i = 1; i <= 10; i++) await page.mouse.move(550 + 12 * i, 250 + 3 * i);
    await page.mouse.up();
    await frames(page, 3);
    const turned = await shot(page, view);
    const d = await diff(page, before, turned);
    check(d > 2, `${backend}: a drag turns the view (mean change ${d.toFixed(2)})`);
    fs.writeFileSync(path.join(out, `drag-${backend}.png`), turned);
    // q1's first coordinate: click the field, type a value, Enter
    const edit = async (x, y, text) => {
      await page.mouse.click(x, y);
      await frames(page, 2);
      await page.keyboard.down("Control"); await page.keyboard.press("KeyA"); await page.keyboard.up("Control");
      await page.keyboard.type(text);
      await page.keyboard.press("Enter");
      await frames(page, 4);
    };
    const pos = JSON.parse(fs.readFileSync(path.join(path.dirname(new URL(import.meta.url).pathname), "panel.json")));
    await edit(pos.q1x[0], pos.q1x[1], "-0.9");
    const edited = await shot(page, view);
    const de = await diff(page, turned, edited);
    check(de > 0.3, `${backend}: a key edit rebuilds the curve (mean change ${de.toFixed(2)})`);
    fs.writeFileSync(path.join(out, `edit-${backend}.png`), edited);
    // off the sphere without "normalize keys": refused, the error in the page, the curve kept
    await page.mouse.click(pos.normalize[0], pos.normalize[1]);
    await frames(page, 3);
    const refused = await shot(page, view);
    await edit(pos.q1x[0], pos.q1x[1], "7");
    const error = await page.$eval("#error", (e) => e.textContent);
    check(/^error: curve\[0\]\.keys: key \d .* is not a point of the unit sphere/.test(error), `${backend}: a bad key shows the error line: '${error}'`);
    const kept = await shot(page, view);
    const dk = await diff(page, refused, kept);
    check(dk < 0.5, `${backend}: and the last curve stays (mean change ${dk.toFixed(2)})`);
    fs.writeFileSync(path.join(out, `bad-key-${backend}.png`), await shot(page));
    check(ours(console).length === 0, `${backend} panel page: no console errors or warnings of ours ${JSON.stringify(ours(console))}`);
    await page.close();
  }
  // orbiting rate at 1280x720 (the benchmark's number, printed, not asserted)
  {
    const { page } = await open(browser, `${server.url}/index.html?scene=squad-sphere&backend=${backend}&panel=off&size=1280x720`, { width: 1280, height: 720 });
    await frames(page, 2);
    const t0 = Date.now();
    await page.mouse.move(640, 360); await page.mouse.down();
    let n0 = Number(await page.$eval("#frames", (e) => e.textContent));
    for (let i = 0; i < 60; i++) { await page.mouse.move(640 + 5 * (i % 40), 360); await new Promise((r) => setTimeout(r, 16)); }
    await page.mouse.up();
    const n1 = Number(await page.$eval("#frames", (e) => e.textContent));
    results[`orbit-fps-${backend}`] = (n1 - n0) / ((Date.now() - t0) / 1000);
    await page.close();
  }
}
// the compute shader on the page's WebGPU against the core on the CPU, every example curve
{
  const { page, title } = await open(browser, `${server.url}/index.html?scene=squad-sphere&backend=webgpu&panel=off&size=320x240`);
  check(title.startsWith("ready webgpu"), `gpu check page: title '${title}'`);
  const r = JSON.parse(await page.evaluate(async () => (await import("/slerpscope_web.js")).gpu_check()));
  const answered = (r.curves ?? []).filter((c) => "worst" in c);
  for (const c of r.curves ?? []) {
    if ("worst" in c) check(c.worst <= r.bound, `WebGPU ${c.curve}: ${c.samples} samples within ${r.bound} of the CPU (worst ${c.worst.toExponential(2)})`);
    else check(/^the GPU does not evaluate/.test(c.refused ?? ""), `WebGPU ${c.curve}: refused with a reason: ${c.refused ?? c.error}`);
  }
  check(!r.error && answered.length >= 10, `WebGPU answered ${answered.length} example curves ${r.error ?? ""}`);
  results["gpu-check-worst"] = Math.max(...answered.map((c) => c.worst));
  await page.close();
}
// a bad address: the error line in the title
{
  const { page, title } = await open(browser, `${server.url}/index.html?scene=nosuch`);
  check(/^error: scene=nosuch: no example of that name/.test(title), `a bad scene name: '${title}'`);
  await page.close();
}
// a bad scene in the address: the command line's line for it
{
  const zlib = await import("node:zlib");
  const code = zlib.deflateRawSync("[[curve]]\nspace = \"sphere\"\nmethod = \"slerp\"\nkeys = [[1, 0, 0], [0, 2, 0]]\n").toString("base64url");
  const { page, title } = await open(browser, `${server.url}/index.html#scene=${code}`);
  check(/^error: scene\.toml: curve\[0\]\.keys: key 1 .*\(line 4\)/.test(title), `a bad scene in #scene=: '${title}'`);
  await page.close();
}
if (fig) {
  const page = await browser.newPage();
  const console = [];
  page.on("console", (m) => console.push({ type: m.type(), text: m.text() }));
  page.on("pageerror", (e) => console.push({ type: "pageerror", text: String(e) }));
  await page.setViewport({ width: 640, height: 480 });
  await page.setOfflineMode(true);
  await page.goto(`file://${path.resolve(fig)}?panel=off&size=640x480`);
  await page.waitForFunction(() => /^(ready|error:)/.test(document.title), { timeout: 120000, polling: 100 }).catch(() => {});
  const title = await page.title();
  check(title.startsWith("ready"), `fig.html from file:// offline: title '${title}'`);
  if (title.startsWith("ready")) {
    await frames(page, 3);
    fs.writeFileSync(path.join(out, "fig.png"), await shot(page));
  }
  check(ours(console).length === 0, `fig.html: no console errors or warnings of ours ${JSON.stringify(ours(console))}`);
  await page.close();
}
fs.writeFileSync(path.join(out, "results.json"), JSON.stringify(results, null, 1));
process.stdout.write(JSON.stringify(results) + "\n");
await browser.close();
server.close();
if (failures.length) {
  process.stdout.write(`${failures.length} browser check(s) failed\n`);
  process.exit(1);
}
