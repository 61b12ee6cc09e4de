// Browser tests of the GUI: the page as a user drives it, in real Chromium.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { join } from "node:path";
import { artifacts, here, launch, startServer } from "./harness.mjs";

let browser;
before(async () => { browser = await launch(); });
after(async () => { await browser?.close(); });

async function openPage(server) {
  const page = await browser.newPage({ viewport: { width: 1400, height: 860 } });
  const problems = [];
  page.on("pageerror", (e) => problems.push(e.message));
  await page.goto(server.url);
  await page.getByTestId("connection").filter({ hasText: "connected" }).waitFor();
  return { page, problems };
}

/** Wait until the element `id` reads `re`, failing at once if the page shows an error. */
async function settled(page, id, re, timeout = 30000) {
  await page.waitForFunction(
    ([id, re]) => new RegExp(re).test(document.getElementById(id).textContent) || !document.getElementById("error").hidden,
    [id, re.source],
    { timeout },
  );
  const error = page.getByTestId("error");
  if (await error.isVisible()) assert.fail(`the page shows an error: ${await error.textContent()}`);
}

/** Drag on the map between two world points (metres). */
async function dragWorld(page, a, b) {
  const p = await page.evaluate((pt) => window.fuzzynav.toClient(pt), a);
  const q = await page.evaluate((pt) => window.fuzzynav.toClient(pt), b);
  await page.mouse.move(p.x, p.y);
  await page.mouse.down();
  await page.mouse.move((p.x + q.x) / 2, (p.y + q.y) / 2, { steps: 4 });
  await page.mouse.move(q.x, q.y, { steps: 4 });
  await page.mouse.up();
}

test("draw an unmapped box on the path, plan, run: the robot reaches the goal without collision", { timeout: 120000 }, async () => {
  const server = await startServer([join(here, "fixtures/open_room.toml")]);
  try {
    const { page, problems } = await openPage(server);
    await assert.doesNotReject(page.getByTestId("scene-name").filter({ hasText: "open room" }).waitFor());

    // An unmapped box across the straight line from (1, 2.5) to (7, 2.5).
    await page.getByTestId("new-unmapped").check();
    await page.getByTestId("tool-rect").click();
    await dragWorld(page, [3.8, 2.2], [4.2, 2.8]);
    const scene = await page.evaluate(() => window.fuzzynav.scene());
    assert.equal(scene.obstacles.length, 1);
    assert.equal(scene.obstacles[0].mapped, false);
    assert.deepEqual(scene.obstacles[0].shape.points, [[3.8, 2.2], [4.2, 2.2], [4.2, 2.8], [3.8, 2.8]]);

    // The planner does not know the box: the path is the straight line.
    await page.getByTestId("plan").click();
    await settled(page, "path-length", / m$/);
    const length = parseFloat(await page.getByTestId("path-length").textContent());
    assert.ok(Math.abs(length - 6.0) < 0.05, `path length ${length}`);

    await page.getByTestId("speed").selectOption("100");
    await page.getByTestId("run").click();
    await settled(page, "run-outcome", /^(reached|collided|stuck|timeout|stopped|failed)$/, 90000);
    const outcome = await page.getByTestId("run-outcome").textContent();
    const collisions = await page.getByTestId("run-collisions").textContent();
    await page.screenshot({ path: join(artifacts, "run-unmapped-box.png") });
    assert.equal(outcome, "reached", await page.getByTestId("run-detail").textContent());
    assert.equal(collisions, "0");
    // The pilot had to avoid the box: it was seen in avoidance mode.
    const avoided = await page.evaluate(() => window.fuzzynav.modes().includes("avoiding"));
    assert.ok(avoided, "the robot never switched to avoiding");

    // Loading another scenario clears the run: no trail, no outcome, no
    // telemetry to export.
    await page.getByTestId("load-file").setInputFiles(join(here, "fixtures/cut_in_two.toml"));
    await page.getByTestId("scene-name").filter({ hasText: "cut in two" }).waitFor();
    assert.equal(await page.getByTestId("run-outcome").textContent(), "—");
    assert.equal(await page.getByTestId("run-collisions").textContent(), "—");
    assert.ok(await page.getByTestId("export-run").isDisabled());
    assert.deepEqual(await page.evaluate(() => window.fuzzynav.modes()), []);
    assert.deepEqual(problems, []);
  } finally {
    server.stop();
  }
});

test("the System select runs the thesis's system: its 367 ms cycle, and the improved one's 200 ms", { timeout: 120000 }, async () => {
  const server = await startServer([join(here, "fixtures/open_room.toml")]);
  try {
    const { page, problems } = await openPage(server);
    await page.getByTestId("speed").selectOption("100");
    for (const [profile, cycle] of [["thesis", 0.2 + 200 / 1200], ["fuzzynav", 0.2]]) {
      await page.getByTestId("profile").selectOption(profile);
      await page.getByTestId("run").click();
      // The previous run's outcome stays on the page until the server says
      // this one started: wait for that first, or the old "reached" passes.
      await settled(page, "run-outcome", /^running$/, 30000);
      await settled(page, "run-outcome", /^(reached|collided|stuck|timeout|stopped|failed)$/, 90000);
      assert.equal(await page.getByTestId("run-outcome").textContent(), "reached", profile);
      const t = await page.evaluate(() => window.fuzzynav.times());
      assert.ok(t.length > 10, `${profile}: ${t.length} frames`);
      const [[c0, t0], [c1, t1]] = [t[0], t[t.length - 1]];
      const mean = (t1 - t0) / (c1 - c0);
      assert.ok(Math.abs(mean - cycle) < 0.02, `${profile}: cycle ${mean} s, expected ${cycle}`);
    }
    assert.deepEqual(problems, []);
  } finally {
    server.stop();
  }
});

test("a malformed scenario file shows its error on the page", { timeout: 30000 }, async () => {
  const server = await startServer([join(here, "fixtures/open_room.toml")]);
  try {
    const { page, problems } = await openPage(server);
    await page.getByTestId("load-file").setInputFiles(join(here, "fixtures/malformed.toml"));
    const error = page.getByTestId("error");
    await error.waitFor({ state: "visible" });
    const text = await error.textContent();
    assert.match(text, /Could not load the scenario/);
    assert.match(text, /malformed\.toml:6:1/);
    assert.match(text, /hieght/);
    // The scene shown is unchanged.
    assert.equal(await page.getByTestId("scene-name").textContent(), "open room");
    await page.screenshot({ path: join(artifacts, "malformed-scenario.png") });
    assert.deepEqual(problems, []);
  } finally {
    server.stop();
  }
});

test("a plan that fails says so once, where the user is looking", { timeout: 30000 }, async () => {
  const server = await startServer([join(here, "fixtures/cut_in_two.toml")]);
  try {
    const { page, problems } = await openPage(server);
    await page.getByTestId("scene-name").filter({ hasText: "cut in two" }).waitFor();
    // Scroll the side panel to the bottom first, as after loading a file.
    await page.getByTestId("load-file").scrollIntoViewIfNeeded();
    await page.getByTestId("plan").click();
    const error = page.getByTestId("error");
    await error.waitFor({ state: "visible" });
    const text = await error.textContent();
    assert.match(text, /^Planning failed: /);
    assert.match(text, /no path/);
    const clauses = text.split(": ").map((c) => c.trim().toLowerCase());
    assert.equal(new Set(clauses).size, clauses.length, `a clause repeats: ${text}`);
    // In the window, not below the fold.
    const box = await error.boundingBox();
    const height = page.viewportSize().height;
    assert.ok(box && box.y >= 0 && box.y + box.height <= height, `error at ${JSON.stringify(box)}`);
    await page.screenshot({ path: join(artifacts, "plan-error.png") });
    // A click dismisses it.
    await error.click();
    assert.ok(await error.isHidden());
    assert.deepEqual(problems, []);
  } finally {
    server.stop();
  }
});

test("two tabs on one server see the same robot", { timeout: 60000 }, async () => {
  const server = await startServer([join(here, "fixtures/open_room.toml")]);
  try {
    const a = await openPage(server);
    const b = await openPage(server);
    // Tab a draws a mapped box and runs; tab b only watches.
    await a.page.getByTestId("tool-rect").click();
    await dragWorld(a.page, [3.8, 2.0], [4.2, 3.0]);
    await a.page.getByTestId("speed").selectOption("100");
    await a.page.getByTestId("run").click();
    for (const { page } of [a, b]) {
      await settled(page, "run-outcome", /^(reached|collided|stuck|timeout|stopped|failed)$/, 30000);
      assert.equal(await page.getByTestId("run-outcome").textContent(), "reached");
    }
    // b got a's scene and path, and the same trail.
    const sb = await b.page.evaluate(() => window.fuzzynav.scene());
    assert.equal(sb.obstacles.length, 1);
    assert.equal(await b.page.getByTestId("path-length").textContent(), await a.page.getByTestId("path-length").textContent());
    const [fa, fb] = [await a.page.evaluate(() => window.fuzzynav.frames()), await b.page.evaluate(() => window.fuzzynav.frames())];
    assert.ok(fa > 50 && fa === fb, `frames ${fa} vs ${fb}`);
    // A third tab opened afterwards draws the whole finished run.
    const c = await openPage(server);
    await settled(c.page, "run-outcome", /^reached$/);
    assert.equal(await c.page.evaluate(() => window.fuzzynav.frames()), fa);
    assert.deepEqual([...a.problems, ...b.problems, ...c.problems], []);
  } finally {
    server.stop();
  }
});
