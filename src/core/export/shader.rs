//! SH coefficients and irradiance matrices as code to paste into a shader
//! (WGSL or GLSL) or as JSON: `shlab sh --format …` and the app's copy
//! buttons print the same text.

/// Shading language of [`shader_constants`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Language {
    Wgsl,
    Glsl,
}

/// `coefficients` (k order) as a constant array named `SH_<KIND>`, and for
/// order ≥ 2 the three matrices M as `SH_M_R/G/B` (column-major; M is
/// symmetric anyway), with a header saying what they are.
pub fn shader_constants(
    language: Language,
    header: &str,
    kind: &str,
    coefficients: &[[f64; 3]],
    matrices: Option<&[[[f64; 4]; 4]; 3]>,
) -> String {
    let wgsl = language == Language::Wgsl;
    let mut out = format!("// {header}\n// Real SH, no Condon-Shortley phase, z up, k = l(l+1)+m.\n");
    let n = coefficients.len();
    let vec3 = if wgsl { "vec3<f32>" } else { "vec3" };
    let items: Vec<String> =
        coefficients.iter().map(|c| format!("{vec3}({:e}, {:e}, {:e})", c[0], c[1], c[2])).collect();
    let name = kind.to_uppercase();
    if wgsl {
        out += &format!(
            "const SH_{name}: array<vec3<f32>, {n}> = array<vec3<f32>, {n}>(\n    {}\n);\n",
            items.join(",\n    ")
        );
    } else {
        out += &format!("const vec3 SH_{name}[{n}] = vec3[{n}](\n    {}\n);\n", items.join(",\n    "));
    }
    if let Some(m) = matrices {
        let vec4 = if wgsl { "vec4<f32>" } else { "vec4" };
        for (channel, mat) in ["R", "G", "B"].iter().zip(m) {
            let cols: Vec<String> = (0..4)
                .map(|c| {
                    let v: Vec<String> = (0..4).map(|r| format!("{:e}", mat[r][c])).collect();
                    format!("{vec4}({})", v.join(", "))
                })
                .collect();
            if wgsl {
                out += &format!("const SH_M_{channel}: mat4x4<f32> = mat4x4<f32>({});\n", cols.join(", "));
            } else {
                out += &format!("const mat4 SH_M_{channel} = mat4({});\n", cols.join(", "));
            }
        }
        out += "// E(n) = dot(n4, M * n4) with n4 = (n, 1), per channel.\n";
    }
    out
}

/// The three matrices as JSON `{"R": [[..4]..4], "G": …, "B": …}` (row-major).
pub fn matrices_json(m: &[[[f64; 4]; 4]; 3]) -> String {
    serde_json::json!({ "R": m[0], "G": m[1], "B": m[2] }).to_string()
}
