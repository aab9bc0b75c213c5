// The experiment page in headless Chromium: a scripted participant answers every trial of a small
// plan by a fixed rule (the two clips whose names sort first), reloads the page mid-way and during
// a break, takes the breaks, and downloads votes.json, which must hold exactly the scripted choices and pass
// `graphbuild table`. Screenshots go to the artifacts folder.
//   node experiment_test.mjs GRAPHBUILD DATA_DIR WORK_DIR [CHROMIUM]
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import puppeteer from "puppeteer-core";

const [graphbuild, dataDir, work, chromium = "/usr/bin/chromium"] = process.argv.slice(2);
const fail = (message) => {
  console.error("FAILED: " + message);
  process.exit(1);
};
const check = (ok, message) => ok || fail(message);

fs.rmSync(work, { recursive: true, force: true });
const page = path.join(work, "page"), downloads = path.join(work, "downloads"), artifacts = path.join(work, "screenshots");
for (const dir of [page, downloads, artifacts]) fs.mkdirSync(dir, { recursive: true });
const walks = path.join(dataDir, "walk_styles", "bandai_namco_2");
const clips = fs.readdirSync(walks).filter((f) => f.endsWith(".bvh")).sort().slice(0, 6).map((f) => path.join(walks, f));
const plan = path.join(work, "plan.json");
execFileSync(graphbuild, ["design", "--clips", ...clips, "--trials", "7", "--seed", "3", "--out", plan]);
execFileSync(graphbuild, ["experiment", "--plan", plan, "--clips", ...clips, "--out", page, "--break-every", "3"]);
const trials = JSON.parse(fs.readFileSync(plan, "utf8")).trials;

const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  args: ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--window-size=1400,900"],
});
try {
  const tab = await browser.newPage();
  await tab.setViewport({ width: 1400, height: 900 });
  const errors = [];
  tab.on("pageerror", (e) => errors.push(String(e)));
  tab.on("console", (m) => m.type() === "error" && errors.push(m.text()));
  const cdp = await tab.createCDPSession();
  await cdp.send("Browser.setDownloadBehavior", { behavior: "allow", downloadPath: downloads });
  const url = "file://" + path.join(page, "index.html");
  await tab.goto(url, { waitUntil: "load" });
  const visible = (id) => tab.$eval("#" + id, (e) => !e.hidden);
  const text = (id) => tab.$eval("#" + id, (e) => e.textContent);

  check(await visible("start-screen"), "the page does not open on the start screen");
  await tab.type("#participant", "scripted-01");
  await tab.click("#start");
  const scripted = [];
  for (let t = 0; t < trials.length; ++t) {
    if (t === 4) {  // a reload mid-way resumes at the same trial
      await tab.reload({ waitUntil: "load" });
      check(!(await visible("start-screen")), "after a reload the page asks for the participant again");
    }
    const onBreak = await visible("break-screen");
    check(onBreak === (t > 0 && t % 3 === 0), `after ${t} trials the break screen is ${onBreak ? "" : "not "}shown; every 3 was asked`);
    if (onBreak) {
      if (t === 3) {  // a reload during a break keeps it
        await tab.reload({ waitUntil: "load" });
        check(await visible("break-screen"), "a reload during a break skipped it");
        await tab.screenshot({ path: path.join(artifacts, "break.png") });
      }
      await tab.click("#continue");
    }
    check(await visible("trial-screen"), `trial ${t + 1} is not shown`);
    check((await text("progress")) === `Trial ${t + 1} of ${trials.length}`, `progress reads '${await text("progress")}' at trial ${t + 1}`);
    const shown = await tab.$$eval(".panel", (panels) => panels.map((p) => p.dataset.clip));
    check(JSON.stringify(shown) === JSON.stringify(trials[t].shown), `trial ${t + 1} shows ${shown}, the plan ${trials[t].shown}`);
    await new Promise((r) => setTimeout(r, 150));  // let the walks play a few frames
    if (t === 0) {
      // Every panel draws a figure: its canvas holds more than the white background.
      const drawn = await tab.$$eval(".panel canvas", (canvases) =>
        canvases.map((c) => {
          const copy = document.createElement("canvas");
          copy.width = c.width;
          copy.height = c.height;
          const g = copy.getContext("2d");
          g.drawImage(c, 0, 0);
          const data = g.getImageData(0, 0, c.width, c.height).data;
          let dark = 0;
          for (let k = 0; k < data.length; k += 4) dark += data[k] < 160 && data[k + 1] < 160 && data[k + 2] < 160;
          return dark;
        }));
      check(drawn.every((dark) => dark > 200), `not every panel draws a figure (dark pixels per panel: ${drawn})`);
      await tab.screenshot({ path: path.join(artifacts, "trial.png") });
    }
    const rule = [...shown].sort().slice(0, 2);
    check(await tab.$eval("#confirm", (b) => b.disabled), "Confirm is enabled before two walks are picked");
    for (const name of rule) await tab.click(`.panel[data-clip="${name}"]`);
    check(!(await tab.$eval("#confirm", (b) => b.disabled)), "Confirm stays disabled with two walks picked");
    await tab.click("#confirm");
    scripted.push({ shown, chosen: shown.filter((name) => rule.includes(name)) });
  }
  check(await visible("done-screen"), "the done screen is not shown after the last trial");
  await tab.screenshot({ path: path.join(artifacts, "done.png") });
  await tab.click("#download");
  const votesPath = path.join(downloads, "votes.json");
  for (let wait = 0; wait < 100 && !fs.existsSync(votesPath); ++wait) await new Promise((r) => setTimeout(r, 100));
  check(fs.existsSync(votesPath), "no votes.json was downloaded");
  const votes = JSON.parse(fs.readFileSync(votesPath, "utf8"));
  check(JSON.stringify(votes.clips) === JSON.stringify(JSON.parse(fs.readFileSync(plan, "utf8")).clips), "votes.json's clips are not the plan's");
  check(votes.trials.length === trials.length, `votes.json holds ${votes.trials.length} trials, not ${trials.length}`);
  votes.trials.forEach((t, k) => {
    check(JSON.stringify(t.shown) === JSON.stringify(scripted[k].shown), `trial ${k + 1}: shown differs`);
    check(JSON.stringify(t.chosen) === JSON.stringify(scripted[k].chosen), `trial ${k + 1}: chose ${t.chosen}, the script ${scripted[k].chosen}`);
    check(t.participant === "scripted-01", `trial ${k + 1}: participant '${t.participant}'`);
  });
  const table = JSON.parse(execFileSync(graphbuild, ["table", votesPath, "--json"], { encoding: "utf8" }));
  const chosenCount = table.chosen.flat().reduce((a, b) => a + (b || 0), 0) / 2;
  check(chosenCount === trials.length, `graphbuild table counts ${chosenCount} choices, not ${trials.length}`);
  check(errors.length === 0, "the page logged errors: " + errors.join("; "));
  console.log(`experiment page: ${trials.length} trials answered, reloaded mid-way, votes.json as scripted; screenshots in ${artifacts}`);
} finally {
  await browser.close();
}
