// Shared set-up for the browser tests: start `fuzzynav gui` on a free port,
// launch Debian's Chromium through playwright-core (no browser download).
import { spawn } from "node:child_process";
import { existsSync, mkdirSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

export const here = dirname(fileURLToPath(import.meta.url));
export const root = resolve(here, "../..");
export const artifacts = join(here, "artifacts");
mkdirSync(artifacts, { recursive: true });

/** The binary under test: $FUZZYNAV_BIN, else the debug build (the one
 * scripts/test has just built; a release build left from earlier may be
 * stale), else the release build. */
export function binary() {
  if (process.env.FUZZYNAV_BIN) return process.env.FUZZYNAV_BIN;
  for (const p of ["target/debug/fuzzynav", "target/release/fuzzynav"]) {
    if (existsSync(join(root, p))) return join(root, p);
  }
  throw new Error("no fuzzynav binary: run `cargo build -p fuzzynav` first (or set FUZZYNAV_BIN)");
}

/** Start `fuzzynav gui <scenario> --bind 127.0.0.1:0`; resolves to {url, stop}. */
export function startServer(args = []) {
  return new Promise((resolveStart, reject) => {
    const child = spawn(binary(), ["gui", ...args, "--bind", "127.0.0.1:0"], {
      cwd: root,
      stdio: ["ignore", "pipe", "pipe"],
    });
    let out = "";
    let err = "";
    const timer = setTimeout(() => reject(new Error(`server did not start:\n${out}\n${err}`)), 15000);
    child.stdout.on("data", (d) => {
      out += d;
      const m = out.match(/open (http:\/\/\S+)/);
      if (m) {
        clearTimeout(timer);
        resolveStart({ url: m[1], stop: () => child.kill("SIGTERM"), output: () => out + err });
      }
    });
    child.stderr.on("data", (d) => { err += d; });
    child.on("exit", (code) => { clearTimeout(timer); reject(new Error(`server exited (${code}):\n${out}\n${err}`)); });
  });
}

/** Headless Chromium with no network chatter (playwright gives it a fresh profile). */
export async function launch() {
  return chromium.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    args: [
      "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync",
    ],
  });
}
