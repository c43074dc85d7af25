// SH irradiance on an equirect grid of normals (probe frame): one texel
// per normal, θ = π(i+½)/H, φ = 2π(j+½)/W, as src/reference.rs. Used to
// read the GPU's SH evaluation back and hold it against the CPU, and to
// show the irradiance environment map.

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let ndc = vec2<f32>(f32((i << 1u) & 2u) * 2.0 - 1.0, f32(i & 2u) * 2.0 - 1.0);
    return vec4<f32>(ndc, 0.0, 1.0);
}

@fragment
fn fs_irradiance_map(@builtin(position) pixel: vec4<f32>) -> @location(0) vec4<f32> {
    let size = vec2<f32>(f32(globals.counts.y), f32(globals.counts.z));
    let theta = PI * pixel.y / size.y;
    let phi = 2.0 * PI * pixel.x / size.x;
    let d = vec3<f32>(sin(theta) * cos(phi), sin(theta) * sin(phi), cos(theta));
    return vec4<f32>(sh_irradiance(d), 1.0);
}
