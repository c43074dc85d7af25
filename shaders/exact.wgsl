// The exact irradiance E(n) = Σ_texels L Δω max(0, n·ω) of an equirect
// probe at any normal, in O(H) per normal instead of O(H·W)
// (src/render/compute/exact.rs).
//
// Every texel of row i shares θ_i and Δω_i, so n·ω = n_z cosθ_i +
// sinθ_i (n_x cosφ + n_y sinφ) = a + r cos(φ − φ0): the lit texels of a
// row (n·ω > 0) are one arc of columns around φ0, all of them, or none.
// Over the arc, Σ L max(0, n·ω) = a·ΣL + n_x sinθ·ΣL cosφ + n_y sinθ·ΣL sinφ,
// and each sum is a difference of two per-row prefix sums. The prefix
// sums are accumulated in f64 on the CPU and sent as two f32 halves
// (high + low, 48 bits together), and a difference is taken half by
// half: next to a bright sun the f32 prefix alone would cancel away the
// faint texels' digits, the split keeps them.
//
// Probe frame (z up), θ_i = π(i+½)/H, φ_j = 2π(j+½)/W: sh::grid_direction.
// WIDTH, HEIGHT and WORKGROUP are prepended from Rust.

const TAU: f32 = 6.28318530717959;
// Floats per prefix entry: Σ L, Σ L cosφ, Σ L sinφ, each RGB.
const ENTRY: u32 = 9u;

// Per row: (cosθ, sinθ, Δω, 0).
@group(0) @binding(0) var<storage, read> rows: array<vec4<f32>>;
// At ((i·(W+1) + k)·9 + q): component q of the sum over columns j < k of row i.
@group(0) @binding(1) var<storage, read> prefix_high: array<f32>;
@group(0) @binding(2) var<storage, read> prefix_low: array<f32>;
// A list of normals (probe frame, unit; w unused) and E at each.
@group(0) @binding(3) var<storage, read> normals: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> irradiance: array<vec4<f32>>;
// Per pixel: xyz = the normal, w = 1 where the mesh covers the pixel.
@group(0) @binding(5) var normal_pixels: texture_2d<f32>;
@group(0) @binding(6) var exact_pixels: texture_storage_2d<rgba32float, write>;

// Σ over columns [first, end) of row `row` of every component: M, C, S (RGB each).
fn arc(row: u32, first: u32, end: u32) -> array<vec3<f32>, 3> {
    let base = row * (WIDTH + 1u) * ENTRY;
    let a = base + first * ENTRY;
    let b = base + end * ENTRY;
    var out: array<vec3<f32>, 3>;
    for (var c = 0u; c < 3u; c = c + 1u) {
        var v = vec3<f32>(0.0);
        for (var ch = 0u; ch < 3u; ch = ch + 1u) {
            let q = 3u * c + ch;
            v[ch] = (prefix_high[b + q] - prefix_high[a + q]) + (prefix_low[b + q] - prefix_low[a + q]);
        }
        out[c] = v;
    }
    return out;
}

fn exact_irradiance_at(n: vec3<f32>) -> vec3<f32> {
    var e = vec3<f32>(0.0);
    let across = length(n.xy);
    let phi0 = atan2(n.y, n.x);
    let w = f32(WIDTH);
    for (var i = 0u; i < HEIGHT; i = i + 1u) {
        let row = rows[i];
        let a = n.z * row.x;
        let r = across * row.y;
        if (a + r <= 0.0) {
            continue; // the whole row is below the horizon
        }
        var sums: array<vec3<f32>, 3>;
        if (a - r >= 0.0) {
            sums = arc(i, 0u, WIDTH); // the whole row is lit
        } else {
            // Lit: |φ_j − φ0| < half (mod 2π), with cos(half) = −a/r.
            let half = acos(clamp(-a / r, -1.0, 1.0));
            let first = i32(ceil((phi0 - half) * w / TAU - 0.5));
            let last = i32(floor((phi0 + half) * w / TAU - 0.5));
            let count = min(last - first + 1, i32(WIDTH));
            if (count <= 0) {
                continue;
            }
            let start = u32(((first % i32(WIDTH)) + i32(WIDTH)) % i32(WIDTH));
            let end = start + u32(count);
            if (end <= WIDTH) {
                sums = arc(i, start, end);
            } else {
                let tail = arc(i, start, WIDTH);
                let head = arc(i, 0u, end - WIDTH);
                sums[0] = tail[0] + head[0];
                sums[1] = tail[1] + head[1];
                sums[2] = tail[2] + head[2];
            }
        }
        e = e + row.z * (a * sums[0] + n.x * row.y * sums[1] + n.y * row.y * sums[2]);
    }
    return e;
}

@compute @workgroup_size(WORKGROUP)
fn exact_at_normals(@builtin(global_invocation_id) id: vec3<u32>) {
    if (id.x >= arrayLength(&normals)) {
        return;
    }
    irradiance[id.x] = vec4<f32>(exact_irradiance_at(normals[id.x].xyz), 1.0);
}

// One invocation per screen pixel. A pixel the normal pass left empty (on
// a silhouette the scene pass may still shade it from a sample inside the
// mesh) takes a covered neighbour's normal.
@compute @workgroup_size(8, 8)
fn exact_at_pixels(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(normal_pixels);
    if (id.x >= size.x || id.y >= size.y) {
        return;
    }
    let p = vec2<i32>(id.xy);
    var n = textureLoad(normal_pixels, p, 0);
    for (var k = 0; k < 9 && n.w == 0.0; k = k + 1) {
        let q = clamp(p + vec2<i32>(k % 3 - 1, k / 3 - 1), vec2<i32>(0), vec2<i32>(size) - 1);
        n = textureLoad(normal_pixels, q, 0);
    }
    if (n.w == 0.0) {
        textureStore(exact_pixels, p, vec4<f32>(0.0));
        return;
    }
    textureStore(exact_pixels, p, vec4<f32>(exact_irradiance_at(normalize(n.xyz)), 1.0));
}
