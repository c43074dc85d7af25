// What the engine tests (engines-test.mjs) share: panoramas written as plain
// float EXR files (what SH Lab reads) beside the same texels in memory (what
// the engines are given), SH Lab's own export of a file, and the measures.
import fs from "node:fs";
import path from "node:path";
import { execFileSync } from "node:child_process";
import { FloatType } from "three";
import { EXRLoader } from "three/examples/jsm/loaders/EXRLoader.js";

/// An equirect panorama: width × height RGB float32 texels, rows top to
/// bottom, columns left to right (the image as it is seen).
export class Panorama {
  constructor(width, height, rgb) {
    this.width = width;
    this.height = height;
    this.rgb = rgb ?? new Float32Array(width * height * 3);
  }
  /// The direction of texel (row, col)'s centre as a longitude (0 at the left
  /// edge, 2π at the right) and a latitude (π/2 at the top).
  static angles(width, height, row, col) {
    return { lon: (2 * Math.PI * (col + 0.5)) / width, lat: Math.PI / 2 - (Math.PI * (row + 0.5)) / height };
  }
}

/// A dim panorama with one bright round patch centred at `column` (a
/// fraction of the width: ½ is the centre column, ¾ three quarters across)
/// on the horizon, `radius` radians across, and a faint sky gradient so that
/// no band is zero.
export function brightPatch(width, height, column, { radius = 0.25, bright = 40, dim = 0.05 } = {}) {
  const p = new Panorama(width, height);
  const c = { lon: 2 * Math.PI * column, lat: 0 };
  const cdir = [Math.cos(c.lat) * Math.cos(c.lon), Math.cos(c.lat) * Math.sin(c.lon), Math.sin(c.lat)];
  for (let row = 0; row < height; row++) {
    for (let col = 0; col < width; col++) {
      const { lon, lat } = Panorama.angles(width, height, row, col);
      const d = [Math.cos(lat) * Math.cos(lon), Math.cos(lat) * Math.sin(lon), Math.sin(lat)];
      const angle = Math.acos(Math.min(1, d[0] * cdir[0] + d[1] * cdir[1] + d[2] * cdir[2]));
      const sky = dim * (1 + 0.5 * Math.sin(lat));
      const v = angle < radius ? bright : sky;
      const i = 3 * (row * width + col);
      p.rgb[i] = v;
      p.rgb[i + 1] = 0.8 * v;
      p.rgb[i + 2] = 0.6 * v;
    }
  }
  return p;
}

/// Writes RGB float32 texels (rows top to bottom) as an uncompressed
/// scanline OpenEXR file: the simplest file every reader takes exactly.
export function writeExr(file, width, height, rgb) {
  const parts = [];
  const str = (s) => Buffer.from(s + "\0", "latin1");
  const i32 = (v) => { const b = Buffer.alloc(4); b.writeInt32LE(v); return b; };
  const f32 = (v) => { const b = Buffer.alloc(4); b.writeFloatLE(v); return b; };
  const attr = (name, type, value) => parts.push(str(name), str(type), i32(value.length), value);
  parts.push(i32(20000630), i32(2));
  const chlist = [];
  for (const ch of ["B", "G", "R"]) chlist.push(str(ch), i32(2), Buffer.from([0, 0, 0, 0]), i32(1), i32(1));
  chlist.push(Buffer.from([0]));
  attr("channels", "chlist", Buffer.concat(chlist));
  attr("compression", "compression", Buffer.from([0]));
  const box = Buffer.concat([i32(0), i32(0), i32(width - 1), i32(height - 1)]);
  attr("dataWindow", "box2i", box);
  attr("displayWindow", "box2i", box);
  attr("lineOrder", "lineOrder", Buffer.from([0]));
  attr("pixelAspectRatio", "float", f32(1));
  attr("screenWindowCenter", "v2f", Buffer.concat([f32(0), f32(0)]));
  attr("screenWindowWidth", "float", f32(1));
  parts.push(Buffer.from([0]));
  const header = Buffer.concat(parts);
  const lineBytes = 8 + 3 * 4 * width;
  const table = Buffer.alloc(8 * height);
  const body = Buffer.alloc(lineBytes * height);
  for (let y = 0; y < height; y++) {
    table.writeBigUInt64LE(BigInt(header.length + table.length + y * lineBytes), 8 * y);
    const o = y * lineBytes;
    body.writeInt32LE(y, o);
    body.writeInt32LE(3 * 4 * width, o + 4);
    for (let x = 0; x < width; x++) {
      const i = 3 * (y * width + x);
      body.writeFloatLE(rgb[i + 2], o + 8 + 4 * x);
      body.writeFloatLE(rgb[i + 1], o + 8 + 4 * (width + x));
      body.writeFloatLE(rgb[i], o + 8 + 4 * (2 * width + x));
    }
  }
  fs.writeFileSync(file, Buffer.concat([header, table, body]));
}

/// Reads an OpenEXR file with three.js's EXRLoader (float), rows turned
/// back to top to bottom (the loader gives them bottom to top, as a
/// texture with flipY false wants them).
export function readExr(file) {
  const loader = new EXRLoader().setDataType(FloatType);
  const buf = fs.readFileSync(file);
  const t = loader.parse(buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength));
  const { width, height } = t;
  const stride = t.data.length / (width * height);
  const rgb = new Float32Array(width * height * 3);
  for (let row = 0; row < height; row++) {
    for (let col = 0; col < width; col++) {
      for (let c = 0; c < 3; c++) rgb[3 * (row * width + col) + c] = t.data[stride * ((height - 1 - row) * width + col) + c];
    }
  }
  return new Panorama(width, height, rgb);
}

/// SH Lab's export of a probe file: `shlab sh FILE --order 2 --format FORMAT`.
export function shlabExport(shlab, file, format, extra = []) {
  return execFileSync(shlab, ["sh", file, "--order", "2", "--format", format, ...extra], { encoding: "utf8" });
}

/// max |a − b| over the largest |b|: the issue's measure ("within 1e-2 of
/// the largest coefficient").
export function relativeResidual(a, b) {
  let diff = 0, big = 0;
  for (let i = 0; i < b.length; i++) {
    diff = Math.max(diff, Math.abs(a[i] - b[i]));
    big = Math.max(big, Math.abs(b[i]));
  }
  return diff / big;
}

export function tempDir(name) {
  const dir = path.join(process.env.TMPDIR || "/tmp", `${name}-${process.pid}`);
  fs.mkdirSync(dir, { recursive: true });
  return dir;
}
