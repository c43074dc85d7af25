// Reading a screenshot back: a minimal PNG decoder (8-bit RGB/RGBA, all
// five filters; node has zlib) and the luminance statistics the browser
// tests judge pixels by. The same functions as in browser-test.mjs.
import zlib from "node:zlib";

/// Decodes an 8-bit RGB or RGBA PNG: { width, height, channels, px }.
export function decodePng(buf) {
  let pos = 8, width = 0, height = 0, channels = 4;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos), type = buf.toString("ascii", pos + 4, pos + 8);
    const data = buf.subarray(pos + 8, pos + 8 + len);
    if (type === "IHDR") { width = data.readUInt32BE(0); height = data.readUInt32BE(4); channels = data[9] === 6 ? 4 : 3; }
    if (type === "IDAT") idat.push(data);
    pos += 12 + len;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels, px = Buffer.alloc(stride * height);
  for (let y = 0; y < height; y++) {
    const f = raw[y * (stride + 1)], row = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; x++) {
      const a = x >= channels ? px[y * stride + x - channels] : 0, b = y > 0 ? px[(y - 1) * stride + x] : 0;
      const c = x >= channels && y > 0 ? px[(y - 1) * stride + x - channels] : 0;
      let v = row[x];
      if (f === 1) v += a; else if (f === 2) v += b; else if (f === 3) v += (a + b) >> 1;
      else if (f === 4) { const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c); v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c; }
      px[y * stride + x] = v & 255;
    }
  }
  return { width, height, channels, px };
}

/// Mean and spread of luminance in a box given as fractions of the image.
export function stats(img, x0, y0, x1, y1) {
  let sum = 0, sum2 = 0, n = 0;
  for (let y = Math.floor(y0 * img.height); y < y1 * img.height; y++) {
    for (let x = Math.floor(x0 * img.width); x < x1 * img.width; x++) {
      const i = (y * img.width + x) * img.channels;
      const l = (img.px[i] + img.px[i + 1] + img.px[i + 2]) / 3;
      sum += l; sum2 += l * l; n++;
    }
  }
  const mean = sum / n;
  return { mean, sd: Math.sqrt(Math.max(sum2 / n - mean * mean, 0)) };
}
