// Babylon.js's own code, from npm, in node: its panorama-to-cube conversion
// (PanoramaToCubeMapTools, what HDRCubeTexture runs on a panorama) and
// CubeMapToSphericalPolynomialTools.ConvertCubeMapToSphericalPolynomial
// (what it runs on every cube texture), against `--format babylon`.
import path from "node:path";
import { PanoramaToCubeMapTools } from "@babylonjs/core/Misc/HighDynamicRange/panoramaToCubemap.js";
import { CubeMapToSphericalPolynomialTools } from "@babylonjs/core/Misc/HighDynamicRange/cubemapToSphericalPolynomial.js";
import { SphericalHarmonics, SphericalPolynomial } from "@babylonjs/core/Maths/sphericalPolynomial.js";
import { Vector3 } from "@babylonjs/core/Maths/math.vector.js";
import { writeExr, shlabExport, relativeResidual } from "./engines-lib.mjs";

/// Babylon's conversion of the panorama to the cube is nearest-texel (no
/// filtering): on a 512² cube from a 1024×512 panorama that leaves up to
/// ~4e-3 of the largest coefficient (measured); a wrong frame leaves > 0.5.
const BABYLON_TOLERANCE = 1e-2;
/// Babylon's `CalcProjectionSpherical` picks the panorama texel with
/// Math.round, not floor: half a texel off in both axes. On sunrise, whose
/// sun is small and (clamped at 4096) still dominant, that leaves 1.4e-2 of
/// the largest term at a 512² cube and 1.5e-2 at 1024² (measured: it does
/// not fall with the cube, so it is the panorama lookup, not the cube).
const BABYLON_SMALL_SUN_TOLERANCE = 3e-2;
/// The same cube texels projected by both (SH Lab reading them as a
/// cross): only float32 texels and the order of the sums separate them.
const SAME_TEXELS_TOLERANCE = 1e-6;
/// The cube face size HDRCubeTexture is given here.
const BABYLON_CUBE = 512;
/// Babylon's frame in SH Lab's world, stated here independently of SH
/// Lab's code: (x, y, z)_babylon = (X, Y, −Z)_world. The same-texel check
/// places Babylon's cube texels into an SH Lab cross with it.
const WORLD_TO_BABYLON = (w) => [w[0], w[1], -w[2]];

const FIELDS = ["x", "y", "z", "xx", "yy", "zz", "xy", "yz", "zx"];
const HARMONICS = ["l00", "l1_1", "l10", "l11", "l2_2", "l2_1", "l20", "l21", "l22"];
const flatPolynomial = (p) => FIELDS.flatMap((f) => [p[f].x, p[f].y, p[f].z]);
const flatHarmonics = (h) => HARMONICS.flatMap((f) => [h[f].x, h[f].y, h[f].z]);

/// SH Lab's export read the way Babylon is given raw radiance harmonics:
/// SphericalHarmonics.FromArray, then the two steps its own projection
/// takes after `addLight` (convertIncidentRadianceToIrradiance, then
/// convertIrradianceToLambertianRadiance), then SphericalPolynomial.FromHarmonics.
function exportAsPolynomial(text) {
  const json = JSON.parse(text);
  if (json.preScaled !== false) throw new Error("--format babylon writes raw harmonics (preScaled: false)");
  const sh = SphericalHarmonics.FromArray(HARMONICS.map((f) => json[f]));
  sh.convertIncidentRadianceToIrradiance();
  sh.convertIrradianceToLambertianRadiance();
  return SphericalPolynomial.FromHarmonics(sh);
}

/// Babylon's cube faces as an SH Lab horizontal cross (4N × 3N): each SH
/// Lab texel takes the Babylon texel that looks the same way, through
/// WORLD_TO_BABYLON and Babylon's own face table (`_FileFaces`), so both
/// project exactly the same texels in the same directions.
function cubeAsCross(cube) {
  const n = cube.size;
  const faces = CubeMapToSphericalPolynomialTools._FileFaces;
  // SH Lab's cross (src/core/probe/layout.rs HCROSS): cell, forward, right, up.
  const cells = [
    [0, 1, [0, 1, 0], [1, 0, 0], [0, 0, 1]], [1, 0, [-1, 0, 0], [0, 0, -1], [0, 1, 0]],
    [1, 1, [0, 0, -1], [1, 0, 0], [0, 1, 0]], [1, 2, [1, 0, 0], [0, 0, 1], [0, 1, 0]],
    [1, 3, [0, 0, 1], [-1, 0, 0], [0, 1, 0]], [2, 1, [0, -1, 0], [1, 0, 0], [0, 0, -1]],
  ];
  const width = 4 * n, height = 3 * n;
  const rgb = new Float32Array(width * height * 3);
  const dot = (a, b) => a[0] * b.x + a[1] * b.y + a[2] * b.z;
  for (const [cr, cc, fwd, right, up] of cells) {
    for (let fr = 0; fr < n; fr++) {
      for (let fc = 0; fc < n; fc++) {
        const a = (2 * (fc + 0.5)) / n - 1, b = 1 - (2 * (fr + 0.5)) / n;
        const e = WORLD_TO_BABYLON([0, 1, 2].map((i) => fwd[i] + a * right[i] + b * up[i]));
        const face = faces.find((f) => Math.abs(dot(e, f.worldAxisForNormal) - 1) < 1e-9);
        const u = dot(e, face.worldAxisForFileX), v = dot(e, face.worldAxisForFileY);
        const x = Math.round(((u + 1) * n) / 2 - 0.5), y = Math.round(((v + 1) * n) / 2 - 0.5);
        const src = cube[face.name], o = 3 * ((cr * n + fr) * width + cc * n + fc), s = 3 * (y * n + x);
        for (let c = 0; c < 3; c++) rgb[o + c] = Math.min(src[s + c], CubeMapToSphericalPolynomialTools.MAX_HDRI_VALUE);
      }
    }
  }
  return { width, height, rgb };
}

export function babylonChecks({ panoramas, shlab, check, readExr, HORIZON, argmax, name }) {
  for (const p of panoramas) {
    const pano = readExr(p.file);
    const cube = PanoramaToCubeMapTools.ConvertPanoramaToCubemap(pano.rgb, pano.width, pano.height, BABYLON_CUBE);
    const own = CubeMapToSphericalPolynomialTools.ConvertCubeMapToSphericalPolynomial(cube);
    // Babylon clamps every channel at MAX_HDRI_VALUE (4096) before it
    // projects; SH Lab does not. Nearest-texel resampling commutes with that
    // clamp, so SH Lab's export of the panorama clamped the same way is what
    // Babylon computes. The bundled suns are brighter than 4096.
    const max = CubeMapToSphericalPolynomialTools.MAX_HDRI_VALUE;
    let file = p.file;
    if (pano.rgb.some((v) => v > max)) {
      file = p.file.replace(/\.exr$/, "-clamped.exr");
      writeExr(file, pano.width, pano.height, pano.rgb.map((v) => Math.min(v, max)));
      const unclamped = relativeResidual(flatPolynomial(exportAsPolynomial(shlabExport(shlab, p.file, "babylon"))), flatPolynomial(own));
      console.log(`     (${p.name} has texels above ${max}: unclamped, SH Lab's export differs from Babylon's by ${unclamped.toExponential(2)} of the largest term)`);
    }
    const text = shlabExport(shlab, file, "babylon");
    const exported = exportAsPolynomial(text);
    const r = relativeResidual(flatPolynomial(exported), flatPolynomial(own));
    const tolerance = p.smallSun ? BABYLON_SMALL_SUN_TOLERANCE : BABYLON_TOLERANCE;
    check(r < tolerance, `Babylon.js ${p.name}: --format babylon vs its panorama conversion + ConvertCubeMapToSphericalPolynomial (${BABYLON_CUBE}² cube): ${r.toExponential(2)} of the largest term (< ${tolerance})`);
    const pre = relativeResidual(flatHarmonics(exported.preScaledHarmonics), flatHarmonics(own.preScaledHarmonics));
    check(pre < tolerance, `Babylon.js ${p.name}: the same through preScaledHarmonics (the PBR shader's input): ${pre.toExponential(2)}`);
    // The same texels: Babylon's cube, read by SH Lab as a cross.
    const cross = cubeAsCross(cube);
    const crossFile = p.file.replace(/\.exr$/, "-babylon-cross.exr");
    writeExr(crossFile, cross.width, cross.height, cross.rgb);
    const same = exportAsPolynomial(shlabExport(shlab, crossFile, "babylon"));
    const rs = relativeResidual(flatPolynomial(same), flatPolynomial(own));
    check(rs < SAME_TEXELS_TOLERANCE, `Babylon.js ${p.name}: the same cube texels (clamped at ${CubeMapToSphericalPolynomialTools.MAX_HDRI_VALUE} as Babylon does) projected by SH Lab: ${rs.toExponential(2)} (< ${SAME_TEXELS_TOLERANCE})`);
    if (p.patch !== undefined) {
      // Where Babylon's cube shows the patch: the direction of its brightest
      // texel by its own face table.
      let best = { v: -1, d: null };
      for (const f of CubeMapToSphericalPolynomialTools._FileFaces) {
        const data = cube[f.name], n = cube.size;
        for (let y = 0; y < n; y++) for (let x = 0; x < n; x++) {
          const v = data[3 * (y * n + x)];
          if (v > best.v) {
            const u = (2 * (x + 0.5)) / n - 1, w = (2 * (y + 0.5)) / n - 1;
            best = { v, d: f.worldAxisForFileX.scale(u).add(f.worldAxisForFileY.scale(w)).add(f.worldAxisForNormal).normalize() };
          }
        }
      }
      const seen = argmax(HORIZON.map((h) => h[0] * best.d.x + h[1] * best.d.y + h[2] * best.d.z));
      // Babylon's shader formula (computeEnvironmentIrradiance, polynomial form) on the export.
      const lit = HORIZON.map((h) => polynomialIrradiance(exported, h));
      check(seen === argmax(lit), `Babylon.js ${p.name}: its cube shows the patch toward ${name(HORIZON[seen])}; SH Lab's export is brightest toward ${name(HORIZON[argmax(lit)])}`);
    }
  }
}

/// Babylon's `computeEnvironmentIrradiance(normal)` in its polynomial form
/// (Shaders/ShadersInclude/harmonicsFunctions.fx, `#else` branch), red channel.
function polynomialIrradiance(p, n) {
  const [x, y, z] = n;
  return p.x.x * x + p.y.x * y + p.z.x * z + p.xx.x * x * x + p.yy.x * y * y + p.zz.x * z * z + p.yz.x * y * z + p.zx.x * z * x + p.xy.x * x * y;
}
