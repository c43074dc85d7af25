// The normal pass of the per-pixel exact irradiance (src/render/compute/
// pixels.rs): every pixel the mesh covers gets its normal where the probe
// was before it turned, R⁻¹·n in the probe frame, the normal the exact
// pass evaluates E at; w = 1 marks it covered. Composed after common.wgsl
// (the Globals uniform and to_unturned_probe), the vertex transform is the
// scene pass's (shaders/scene.wgsl, vs_mesh).

struct NormalIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
};

struct NormalOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
};

@vertex
fn vs_normals(v: NormalIn) -> NormalOut {
    var out: NormalOut;
    out.clip = globals.view_proj * vec4<f32>(v.position, 1.0);
    out.normal = v.normal;
    return out;
}

@fragment
fn fs_normals(in: NormalOut) -> @location(0) vec4<f32> {
    return vec4<f32>(to_unturned_probe(normalize(in.normal)), 1.0);
}
