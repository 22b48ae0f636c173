// Reads swarmmap's MCAP recordings with Foxglove's own libraries, which we did not write: the
// indexed reader (@mcap/core, the file through @mcap/nodejs) checks the footer, the summary and
// its CRC and the chunk indexes; the stream reader reads every record in file order, checking
// each chunk's CRC; @foxglove/rosmsg parses each schema (ros2msg) and
// @foxglove/rosmsg2-serialization decodes every message with it (cdr). Chunks are decompressed
// by the zstd and lz4 command-line tools (Debian's zstd and lz4 packages).
//
// node read_recording.mjs FILE.mcap [--csv trajectories.csv] [--metrics metrics.json]
//                                    [--robots N] [--map] [--rab] [--truth] [--every K]
//                                    [--layout docs/foxglove-layout.json]
//                                    [--trajectory GET_runs_k_trajectory.json]
// Prints one line of figures and exits 0, or names the first check that failed and exits 1.
import { spawnSync } from "node:child_process";
import { open, readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import { crc32 } from "@foxglove/crc";

const args = process.argv.slice(2);
const file = args[0];
const opt = (name) => {
  const i = args.indexOf(name);
  return i > 0 ? args[i + 1] : undefined;
};
const flag = (name) => args.includes(name);

function fail(what) {
  console.error(`${file}: ${what}`);
  process.exit(1);
}
function check(ok, what) {
  if (!ok) fail(what);
}

function decompress(tool, input) {
  const r = spawnSync(tool, ["-d", "-c", "-q"], { input, maxBuffer: 1 << 30 });
  if (r.status !== 0) throw new Error(`${tool} -d failed: ${r.stderr}`);
  return new Uint8Array(r.stdout.buffer, r.stdout.byteOffset, r.stdout.byteLength);
}
const decompressHandlers = {
  zstd: (buf, size) => {
    const out = decompress("zstd", buf);
    if (BigInt(out.byteLength) !== size) throw new Error("zstd: size differs from the chunk's");
    return out;
  },
  lz4: (buf, size) => {
    const out = decompress("lz4", buf);
    if (BigInt(out.byteLength) !== size) throw new Error("lz4: size differs from the chunk's");
    return out;
  },
};

const bytes = new Uint8Array(await readFile(file));

// 1. the indexed reader: footer, summary (with its CRC), statistics, chunk indexes
const handle = await open(file, "r");
const reader = await McapIndexedReader.Initialize({
  readable: new FileHandleReadable(handle),
  decompressHandlers,
});
check(reader.header.profile === "ros2", `profile is '${reader.header.profile}', not ros2`);
const stats = reader.statistics;
check(stats !== undefined, "no statistics record in the summary");
check(reader.chunkIndexes.length > 0, "no chunk index in the summary");
check(stats.chunkCount === reader.chunkIndexes.length, "statistics' chunk count != chunk indexes");

const decoders = new Map();
for (const [id, ch] of reader.channelsById) {
  const schema = reader.schemasById.get(ch.schemaId);
  check(schema !== undefined, `channel ${ch.topic} has no schema in the summary`);
  check(schema.encoding === "ros2msg", `${ch.topic}: schema encoding ${schema.encoding}`);
  check(ch.messageEncoding === "cdr", `${ch.topic}: message encoding ${ch.messageEncoding}`);
  const text = new TextDecoder().decode(schema.data);
  decoders.set(id, { topic: ch.topic, type: schema.name, reader: new MessageReader(parse(text, { ros2: true })) });
}

// 2. every message through the index, decoded with its schema
const byTopic = new Map();
let indexed = 0;
for await (const m of reader.readMessages()) {
  const d = decoders.get(m.channelId);
  check(d !== undefined, `a message on unknown channel ${m.channelId}`);
  let msg;
  try {
    msg = d.reader.readMessage(m.data);
  } catch (e) {
    fail(`${d.topic} (${d.type}) message ${m.sequence} does not decode: ${e.message}`);
  }
  if (!byTopic.has(d.topic)) byTopic.set(d.topic, []);
  byTopic.get(d.topic).push({ t: m.logTime, msg, seq: m.sequence });
  ++indexed;
}
check(BigInt(indexed) === stats.messageCount, `index read ${indexed} messages, statistics say ${stats.messageCount}`);
for (const [id, n] of stats.channelMessageCounts) {
  const topic = decoders.get(id).topic;
  check(BigInt(byTopic.get(topic)?.length ?? 0) === n, `${topic}: count differs from statistics`);
}
const metadata = [];
for await (const m of reader.readMetadata()) metadata.push(m);
check(metadata.length === reader.metadataIndexes.length, "metadata records differ from their index");
await handle.close();

// 3. the stream reader: every record in file order, chunk CRCs checked; log times never go back
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
stream.append(bytes);
let streamed = 0;
let lastTime = -1n;
const perChannelTime = new Map();
let dataEnd;
for (let r; (r = stream.nextRecord()); ) {
  if (r.type === "Message") {
    ++streamed;
    check(r.logTime >= lastTime, `log time goes back at message ${streamed} (${r.logTime} < ${lastTime})`);
    lastTime = r.logTime;
    const prev = perChannelTime.get(r.channelId) ?? -1n;
    check(r.logTime >= prev, `channel ${r.channelId}: log time goes back`);
    perChannelTime.set(r.channelId, r.logTime);
  }
  if (r.type === "DataEnd") dataEnd = r;
}
check(stream.done(), "the stream reader did not reach the end magic");
check(streamed === indexed, `stream read ${streamed} messages, index ${indexed}`);
// the data section's CRC: every byte from the file's start up to the Data End record
check(dataEnd !== undefined && dataEnd.dataSectionCrc !== 0, "no data section CRC");
const dataEndAt = Number(reader.footer.summaryStart) - (1 + 8 + 4);
check(bytes[dataEndAt] === 0x0f, "the record before the summary is not Data End");
check(crc32(bytes.subarray(0, dataEndAt)) === dataEnd.dataSectionCrc, "data section CRC differs");

// 4. what a run holds
const need = (topic) => {
  const v = byTopic.get(topic);
  check(v && v.length > 0, `no messages on ${topic}`);
  return v;
};
const poses = need("/poses");
const robots = opt("--robots") ? Number(opt("--robots")) : poses[0].msg.poses.length;
for (const p of poses) check(p.msg.poses.length === robots, `/poses at ${p.t}: ${p.msg.poses.length} poses, not ${robots}`);
for (const p of need("/tf")) check(p.msg.transforms.length === robots, "/tf: not one transform per robot");
check(need("/tf_static")[0].msg.transforms.length === robots * 8, "/tf_static: not 8 sensor frames per robot");
for (let k = 0; k < robots; ++k) {
  const ir = need(`/robot_${k}/ir`);
  check(ir.length === poses.length * 8, `/robot_${k}/ir: ${ir.length} ranges for ${poses.length} steps`);
  for (const r of ir) {
    const { range, min_range, max_range, radiation_type } = r.msg;
    check(radiation_type === 1, "a Range that is not INFRARED");
    check(range === Infinity || (range >= min_range && range <= max_range), `IR range ${range} outside [${min_range}, ${max_range}]`);
  }
}
let mapCount = 0;
if (flag("--map")) {
  for (const m of need("/map")) {
    const { width, height } = m.msg.info;
    check(m.msg.data.length === width * height, `/map at ${m.t}: ${m.msg.data.length} cells, not ${width} x ${height}`);
    for (const v of m.msg.data) check(v === -1 || (v >= 0 && v <= 100), `/map: cell value ${v}`);
    ++mapCount;
  }
  check(need("/map").at(-1).t === poses.at(-1).t, "/map: no map at the end");
}
let connected;
if (flag("--rab")) {
  for (const m of need("/rab/links")) {
    const mk = m.msg.markers[0];
    check(mk.type === 5 && mk.points.length % 2 === 0 && mk.colors.length === mk.points.length, "/rab/links: not a LINE_LIST of pairs");
  }
  connected = need("/rab/connected_fraction").at(-1).msg.data;
}
if (flag("--truth")) {
  const truth = need("/truth/poses");
  check(truth.length === poses.length, "/truth/poses: not beside every /poses");
}
check(metadata.some((m) => m.name === "swarmmap.run"), "no swarmmap.run metadata");
const run = Object.fromEntries(metadata.find((m) => m.name === "swarmmap.run").metadata);
for (const key of ["arena", "seed", "robots", "steps", "control_period_s"])
  check(run[key] !== undefined, `metadata: no ${key}`);

// 5. the poses equal the trajectory CSV of the same run (and the IR ranges fall as readings rise)
const every = Number(opt("--every") ?? 1);
const period_ns = BigInt(Math.round(Number(run.control_period_s) * 1e9));
let compared = 0;
if (opt("--csv")) {
  const truthPoses = byTopic.get("/truth/poses") ?? poses;  // the CSV holds the true poses
  const at = new Map(truthPoses.map((p) => [p.t, p.msg.poses]));
  const irAt = new Map();
  for (let k = 0; k < robots; ++k) for (const r of byTopic.get(`/robot_${k}/ir`)) {
    const key = `${r.t}/${k}`;
    if (!irAt.has(key)) irAt.set(key, []);
    irAt.get(key).push(r.msg.range);
  }
  const pairs = [];
  const lines = (await readFile(opt("--csv"), "utf8")).trim().split("\n").slice(1);
  const steps = Number(run.steps);
  for (const line of lines) {
    const f = line.split(",");
    const step = Number(f[0]), robot = Number(f[1]);
    const last = step === Number(lines.at(-1).split(",")[0]);
    if (step % every !== 0 && !last) continue;
    const t = BigInt(step) * period_ns;
    const ps = at.get(t);
    check(ps !== undefined, `no pose message at step ${step} (log time ${t})`);
    const p = ps[robot];
    const [x, y, yaw] = [Number(f[2]), Number(f[3]), Number(f[4])];
    check(p.position.x === x && p.position.y === y && p.position.z === 0, `step ${step} robot ${robot}: position differs from the CSV`);
    const qyaw = 2 * Math.atan2(p.orientation.z, p.orientation.w);
    const dyaw = Math.atan2(Math.sin(qyaw - yaw), Math.cos(qyaw - yaw));
    check(Math.abs(dyaw) < 1e-12, `step ${step} robot ${robot}: yaw differs from the CSV by ${dyaw}`);
    const ranges = irAt.get(`${t}/${robot}`);
    for (let s = 0; s < 8; ++s) pairs.push([Number(f[5 + s]), ranges[s]]);
    ++compared;
  }
  check(compared === robots * poses.length, `compared ${compared} poses, recorded ${robots * poses.length}`);
  check(steps >= poses.length, "more pose messages than steps");
  // a long run sees walls (finite ranges) and open floor (+inf: the reading at or below the
  // table's far end)
  if (pairs.length >= 8000) {
    const inf = pairs.filter((p) => p[1] === Infinity).length;
    check(inf > 0 && inf < pairs.length, `IR: ${inf} of ${pairs.length} ranges are +inf`);
  }
  pairs.sort((a, b) => a[0] - b[0]);
  for (let i = 1; i < pairs.length; ++i)
    check(pairs[i][1] <= pairs[i - 1][1], `IR: reading ${pairs[i][0]} gives a longer range than ${pairs[i - 1][0]}`);
}
// ... or the server's trajectory of the same run (GET /v1/replays/{id}/runs/{k}/trajectory:
// poses[s][robot] = [x, y, yaw] after step s + 1)
if (opt("--trajectory")) {
  const doc = JSON.parse(await readFile(opt("--trajectory"), "utf8"));
  const steps = doc.trajectory.poses;
  const truthPoses = byTopic.get("/truth/poses") ?? poses;
  const at = new Map(truthPoses.map((p) => [p.t, p.msg.poses]));
  for (let s = 0; s < steps.length; ++s) {
    const step = s + 1;
    if (step % every !== 0 && s !== steps.length - 1) continue;
    const ps = at.get(BigInt(step) * period_ns);
    check(ps !== undefined && ps.length === steps[s].length, `no pose message of ${steps[s].length} robots at step ${step}`);
    for (let r = 0; r < ps.length; ++r) {
      const [x, y, yaw] = steps[s][r];
      check(ps[r].position.x === x && ps[r].position.y === y, `step ${step} robot ${r}: position differs from the trajectory`);
      const qyaw = 2 * Math.atan2(ps[r].orientation.z, ps[r].orientation.w);
      check(Math.abs(Math.atan2(Math.sin(qyaw - yaw), Math.cos(qyaw - yaw))) < 1e-12, `step ${step} robot ${r}: yaw differs from the trajectory`);
      ++compared;
    }
  }
  check(compared === robots * poses.length, `compared ${compared} poses, recorded ${robots * poses.length}`);
}
if (opt("--metrics") && connected !== undefined) {
  const m = JSON.parse(await readFile(opt("--metrics"), "utf8"));
  check(Math.abs(m.connected_fraction - connected) < 1e-12, `connected fraction ${connected}, the run's metrics say ${m.connected_fraction}`);
}
// 6. the Foxglove layout in docs/ names only topics a recording has
if (opt("--layout")) {
  const layout = JSON.parse(await readFile(opt("--layout"), "utf8"));
  const named = new Set();
  for (const panel of Object.values(layout.configById)) {
    for (const t of Object.keys(panel.topics ?? {})) named.add(t);
    for (const p of panel.paths ?? []) named.add(p.value.split(".")[0]);
    if (panel.topicPath) named.add(panel.topicPath.split(".")[0]);
  }
  check(named.size > 0, "the layout names no topic");
  for (const t of named) {
    if ((t.startsWith("/truth") && !flag("--truth")) || (t.startsWith("/rab") && !flag("--rab")) ||
        (t === "/map" && !flag("--map")))
      continue;
    check(byTopic.has(t), `the layout shows ${t}, which the recording does not have`);
  }
}
const topics = [...byTopic.keys()].length;
console.log(`${file}: ok: ${indexed} messages on ${topics} topics in ${stats.chunkCount} chunks ` +
  `(${reader.chunkIndexes[0].compression || "none"}), ${bytes.length} bytes, ${robots} robots x ${poses.length} steps, ` +
  `${mapCount} maps, ${compared} poses equal to the run's trajectory`);
