// Makes a screenshot for the docs: a scenario (default: the GUI's default)
// planned and run in the GUI. Not a test; run by hand after
// `cargo build -p fuzzynav`:
//   node tests/browser/make-screenshot.mjs [scenario.toml] [out.png]
import { join } from "node:path";
import { launch, root, startServer } from "./harness.mjs";

const args = process.argv[2] ? [process.argv[2]] : [];
const server = await startServer(args);
const browser = await launch();
try {
  const page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
  await page.goto(server.url);
  await page.getByTestId("connection").filter({ hasText: "connected" }).waitFor();
  await page.getByTestId("show-grown").check();
  await page.getByTestId("speed").selectOption("100");
  await page.getByTestId("run").click();
  await page.waitForFunction(
    () => /^(reached|collided|stuck|timeout|stopped|failed)$/.test(document.getElementById("run-outcome").textContent)
      || !document.getElementById("error").hidden,
    null,
    { timeout: 120000 },
  );
  await page.waitForTimeout(300);
  const out = process.argv[3] || join(root, "docs/gui.png");
  await page.screenshot({ path: out });
  console.log(`wrote ${out}: ${await page.getByTestId("run-outcome").textContent()}`);
} finally {
  await browser.close();
  server.stop();
}
