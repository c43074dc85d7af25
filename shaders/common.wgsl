// Uniforms every pipeline shares, and the frames of src/probe/layout.rs.
// MAX_LIGHTS, SH_MAX_ORDER, SH_MAX_COEFFICIENTS and ERROR_RAMP come from
// Rust (src/render/shader.rs prepends them), so both sides share one value.

const PI: f32 = 3.14159265358979;

struct Light {
    // xyz: position (w = 1, point) or direction towards the light (w = 0).
    position: vec4<f32>,
    // rgb: colour × intensity.
    color: vec4<f32>,
    // xyz: (a, b, c) of f_att = 1/(a + b d + c d²); w: 1 if on.
    attenuation: vec4<f32>,
};

struct Globals {
    view_proj: mat4x4<f32>,
    inv_view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    // k_a, k_d, k_s, m
    material: vec4<f32>,
    albedo: vec4<f32>,
    // I_a
    ambient: vec4<f32>,
    // exposure, split view's divider (framebuffer x), bump strength, error range
    params: vec4<f32>,
    // light count, irradiance map width, height, -
    counts: vec4<u32>,
    // R⁻¹ of the probe rotation (world frame): a world direction now →
    // where it was in the unturned probe. The SH coefficients arrive turned
    // already; the probe's textures are looked up through this.
    probe_inverse: mat3x3<f32>,
    lights: array<Light, MAX_LIGHTS>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

#ifdef EFFECT_SH || EFFECT_EXACT || EFFECT_ERROR || EFFECT_REFLECTION || EFFECT_BACKGROUND || EFFECT_RADIANCE || EFFECT_SPLIT
// World (+Y up, −Z forward) to probe frame (z up): (x, y, z)_probe = (Z, −X, Y)_world.
fn to_probe(world: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(world.z, -world.x, world.y);
}

// Where a world direction of the turned probe lies in the probe's own
// (unturned) textures: R⁻¹·d, then the probe frame.
fn to_unturned_probe(world: vec3<f32>) -> vec3<f32> {
    return to_probe(globals.probe_inverse * world);
}

// Equirect texture coordinates of a probe-frame direction: u = φ/2π, v = θ/π.
fn equirect_uv(d: vec3<f32>) -> vec2<f32> {
    let phi = atan2(d.y, d.x);
    let u = select(phi, phi + 2.0 * PI, phi < 0.0) / (2.0 * PI);
    let v = acos(clamp(d.z, -1.0, 1.0)) / PI;
    return vec2<f32>(u, v);
}

// Bilinear lookup of an equirect float texture (probe frame) by hand,
// wrapping in φ and clamping in θ: float32 textures are not filterable on
// every backend (WebGL2 among them), and texel loads need no sampler.
fn equirect_bilinear(t: texture_2d<f32>, d: vec3<f32>) -> vec3<f32> {
    let size = vec2<i32>(textureDimensions(t));
    let uv = equirect_uv(d);
    let x = uv.x * f32(size.x) - 0.5;
    let y = clamp(uv.y * f32(size.y) - 0.5, 0.0, f32(size.y - 1));
    let x0 = i32(floor(x));
    let y0 = i32(floor(y));
    let f = vec2<f32>(x - f32(x0), y - f32(y0));
    let xa = ((x0 % size.x) + size.x) % size.x;
    let xb = (xa + 1) % size.x;
    let yb = min(y0 + 1, size.y - 1);
    let top = mix(textureLoad(t, vec2<i32>(xa, y0), 0).rgb, textureLoad(t, vec2<i32>(xb, y0), 0).rgb, f.x);
    let bottom = mix(textureLoad(t, vec2<i32>(xa, yb), 0).rgb, textureLoad(t, vec2<i32>(xb, yb), 0).rgb, f.x);
    return mix(top, bottom, f.y);
}
#endif
