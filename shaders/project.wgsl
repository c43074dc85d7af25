// Projection of a probe onto SH on the GPU: L_lm = Σ_texels L Δω Y_lm(ω),
// as a deterministic two-stage reduction (src/render/compute/project.rs).
//
// Stage 1 (`partial_sums`): each workgroup of WORKGROUP invocations takes
// one block of texels; each invocation sums Y_lm(ω)·(L Δω) over its share
// in f32, then the workgroup adds its invocations' sums by a fixed binary
// tree in workgroup memory, coefficient by coefficient, and writes one
// partial sum per (workgroup, coefficient, channel).
// Stage 2 (`final_sum`): one invocation per coefficient adds the
// workgroups' partials in workgroup order with a compensated (Kahan) sum.
// No float atomics anywhere: the same inputs give the same bits every run.
//
// Y_lm is evaluated exactly as src/sh/mod.rs (`ShBasis::eval`) does it: the
// fully normalised recurrence in l for each m, with sin^m θ (cos mφ, sin mφ)
// taken as Re/Im (x + iy)^m; real SH, orthonormal, no Condon–Shortley
// phase, k = l(l+1)+m, probe frame (z up). The recurrence constants are
// `ShBasis::<f32>::packed()`.
//
// ORDER, COEFFICIENTS and WORKGROUP are prepended from Rust.

struct Texel {
    // xyz: the texel's centre direction (probe frame, unit), w unused.
    direction: vec4<f32>,
    // rgb: L·Δω, radiance times the texel's solid angle; w unused.
    weighted: vec4<f32>,
};

struct Params {
    // Texels in this batch.
    texel_count: u32,
    // Index of this batch's first workgroup among all partials.
    first_group: u32,
    // Texels each invocation adds (strided by WORKGROUP).
    texels_per_invocation: u32,
    // Stage 2: how many workgroup partials there are in all.
    group_count: u32,
};

@group(0) @binding(0) var<storage, read> texels: array<Texel>;
// At k = index(l, m), m ≥ 0: xy = (a_lm, b_lm); at k = index(m, m) also
// z = the seed P̄_m^m (√2 included for m > 0) and w = √(2m+3).
@group(0) @binding(1) var<storage, read> basis: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> partials: array<vec4<f32>>;
@group(0) @binding(3) var<uniform> params: Params;
@group(0) @binding(4) var<storage, read_write> coefficients: array<vec4<f32>>;

var<workgroup> tree: array<vec3<f32>, WORKGROUP>;

@compute @workgroup_size(WORKGROUP)
fn partial_sums(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) lane: u32) {
    var sums: array<vec3<f32>, COEFFICIENTS>;
    let block = group.x * WORKGROUP * params.texels_per_invocation;
    for (var i = 0u; i < params.texels_per_invocation; i = i + 1u) {
        // Neighbouring invocations read neighbouring texels.
        let t = block + i * WORKGROUP + lane;
        if (t >= params.texel_count) {
            break;
        }
        let d = texels[t].direction.xyz;
        let w = texels[t].weighted.rgb;
        var c = 1.0; // Re (x + iy)^m
        var s = 0.0; // Im (x + iy)^m
        for (var m = 0u; m <= ORDER; m = m + 1u) {
            let diagonal = basis[m * m + 2u * m];
            var prev2 = diagonal.z; // l = m
            sums[m * m + 2u * m] += w * prev2 * c;
            if (m > 0u) {
                sums[m * m] += w * prev2 * s;
            }
            if (m + 1u <= ORDER) {
                var prev1 = diagonal.w * d.z * prev2; // l = m + 1
                let centre = (m + 1u) * (m + 2u);
                sums[centre + m] += w * prev1 * c;
                if (m > 0u) {
                    sums[centre - m] += w * prev1 * s;
                }
                for (var l = m + 2u; l <= ORDER; l = l + 1u) {
                    let ab = basis[l * (l + 1u) + m].xy;
                    let p = ab.x * (d.z * prev1 - ab.y * prev2);
                    let centre_l = l * (l + 1u);
                    sums[centre_l + m] += w * p * c;
                    if (m > 0u) {
                        sums[centre_l - m] += w * p * s;
                    }
                    prev2 = prev1;
                    prev1 = p;
                }
            }
            let next_c = c * d.x - s * d.y;
            s = c * d.y + s * d.x;
            c = next_c;
        }
    }
    // The workgroup's sum of each coefficient: a fixed binary tree.
    for (var k = 0u; k < COEFFICIENTS; k = k + 1u) {
        tree[lane] = sums[k];
        workgroupBarrier();
        for (var stride = WORKGROUP / 2u; stride > 0u; stride = stride / 2u) {
            if (lane < stride) {
                tree[lane] = tree[lane] + tree[lane + stride];
            }
            workgroupBarrier();
        }
        if (lane == 0u) {
            partials[(params.first_group + group.x) * COEFFICIENTS + k] = vec4<f32>(tree[0], 0.0);
        }
        workgroupBarrier();
    }
}

@compute @workgroup_size(WORKGROUP)
fn final_sum(@builtin(global_invocation_id) id: vec3<u32>) {
    let k = id.x;
    if (k >= COEFFICIENTS) {
        return;
    }
    var sum = vec3<f32>(0.0);
    var carry = vec3<f32>(0.0);
    for (var g = 0u; g < params.group_count; g = g + 1u) {
        let y = partials[g * COEFFICIENTS + k].xyz - carry;
        let t = sum + y;
        carry = (t - sum) - y;
        sum = t;
    }
    coefficients[k] = vec4<f32>(sum, 0.0);
}
