// Shared helpers of the web viewer's browser tests: a static server for web/dist (and any
// other folder), and headless Chromium with WebGPU or WebGL2 on SwiftShader.
import http from "node:http";
import fs from "node:fs";
import path from "node:path";
import puppeteer from "puppeteer-core";

const TYPES = { ".html": "text/html", ".js": "text/javascript", ".wasm": "application/wasm", ".toml": "text/plain", ".png": "image/png" };

/// Serves `root` on a free port of 127.0.0.1; resolves to { url, close }.
export function serve(root) {
  return new Promise((resolve) => {
    const server = http.createServer((req, res) => {
      const p = path.join(root, decodeURIComponent(new URL(req.url, "http://x").pathname));
      if (!p.startsWith(root) || !fs.existsSync(p) || fs.statSync(p).isDirectory()) {
        res.writeHead(404).end();
        return;
      }
      res.writeHead(200, { "content-type": TYPES[path.extname(p)] ?? "application/octet-stream" });
      fs.createReadStream(p).pipe(res);
    });
    server.listen(0, "127.0.0.1", () => resolve({ url: `http://127.0.0.1:${server.address().port}`, close: () => server.close() }));
  });
}

/// Headless Chromium (Debian's) with SwiftShader's WebGL2 and WebGPU.
export function launch() {
  return puppeteer.launch({
    executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
    headless: true,
    args: [
      "--no-sandbox", "--headless=new", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
      "--enable-unsafe-webgpu", "--enable-features=Vulkan", "--use-vulkan=swiftshader",
      "--disable-background-networking", "--disable-component-update", "--disable-sync",
      "--no-first-run", "--disable-quic", "--hide-scrollbars",
    ],
  });
}

/// Opens `url` in a new page of `browser`; resolves once the title begins with `ready` or
/// `error:` (or after `timeout` ms), with the page, its title and its console messages.
export async function open(browser, url, { width = 640, height = 480, timeout = 120000 } = {}) {
  const page = await browser.newPage();
  await page.setViewport({ width, height });
  const console = [];
  page.on("console", (m) => console.push({ type: m.type(), text: m.text() }));
  page.on("pageerror", (e) => console.push({ type: "pageerror", text: String(e) }));
  await page.goto(url);
  let title = "";
  try {
    await page.waitForFunction(() => /^(ready|error:)/.test(document.title), { timeout, polling: 100 });
  } catch (e) {
    title = `timeout: ${await page.title()}`;
  }
  title = title || (await page.title());
  return { page, title, console };
}

/// Resolves once the page has drawn `n` more frames.
export async function frames(page, n, timeout = 60000) {
  const f0 = Number(await page.$eval("#frames", (e) => e.textContent));
  await page.waitForFunction((f) => Number(document.getElementById("frames").textContent) >= f, { timeout, polling: 50 }, f0 + n);
}
