//! Every mesh: triangles wind counter-clockwise seen from where their
//! normals point (so `front_facing` is true on the outside), normals are
//! unit and point outward, and the teapot is the teapot.

use shlab_core::scene::{Mesh, MeshKind};

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Share of triangles whose winding may disagree with their vertex normals:
/// degenerate slivers at the sphere poles and teapot lid tip.
const WINDING_DISAGREEMENT: f64 = 0.005;

#[test]
fn winding_agrees_with_normals_and_normals_are_unit() {
    for kind in MeshKind::ALL {
        let mesh = Mesh::build(kind);
        assert!(!mesh.indices.is_empty() && mesh.indices.len().is_multiple_of(3));
        for v in &mesh.vertices {
            let n = dot(v.normal, v.normal).sqrt();
            assert!((n - 1.0).abs() < 1e-4, "{kind:?}: normal length {n}");
            assert!(v.position.iter().all(|x| x.is_finite()));
        }
        let (mut agree, mut disagree) = (0usize, 0usize);
        for tri in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|i| mesh.vertices[tri[i] as usize]);
            let face = cross(sub(b.position, a.position), sub(c.position, a.position));
            if dot(face, face) < 1e-14 {
                continue; // degenerate (pole)
            }
            let n = [0, 1, 2].iter().fold([0.0; 3], |s, &i| {
                let v = [a, b, c][i].normal;
                [s[0] + v[0], s[1] + v[1], s[2] + v[2]]
            });
            if dot(face, n) > 0.0 { agree += 1 } else { disagree += 1 }
        }
        let share = disagree as f64 / (agree + disagree) as f64;
        assert!(
            share <= WINDING_DISAGREEMENT,
            "{kind:?}: {disagree} of {} triangles wind against their normals",
            agree + disagree
        );
    }
}

#[test]
fn closed_meshes_have_outward_normals() {
    // Divergence theorem: ∮ p·n dA = 3 V > 0 when normals point out.
    for kind in [MeshKind::Sphere, MeshKind::Torus, MeshKind::Teapot] {
        let mesh = Mesh::build(kind);
        let mut flux = 0.0f64;
        let mut normal_flux = 0.0f64;
        for tri in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|i| mesh.vertices[tri[i] as usize]);
            let face = cross(sub(b.position, a.position), sub(c.position, a.position));
            let centre = [0, 1, 2].map(|k| (a.position[k] + b.position[k] + c.position[k]) / 3.0);
            flux += dot(centre, face) as f64 / 2.0;
            let area = dot(face, face).sqrt() / 2.0;
            let n = [0, 1, 2].map(|k| (a.normal[k] + b.normal[k] + c.normal[k]) / 3.0);
            normal_flux += (dot(centre, n) * area) as f64;
        }
        assert!(flux > 0.0, "{kind:?}: volume {}", flux / 3.0);
        assert!(normal_flux > 0.0, "{kind:?}: vertex normals point inward ({normal_flux})");
        if kind == MeshKind::Sphere {
            let volume = flux / 3.0;
            assert!((volume - 4.0 / 3.0 * std::f64::consts::PI).abs() < 0.02, "unit sphere volume {volume}");
        }
    }
}

#[test]
fn the_teapot_has_32_patches_and_stands_upright() {
    let mesh = Mesh::build(MeshKind::Teapot);
    let per_patch = 11 * 11;
    assert_eq!(mesh.vertices.len(), 32 * per_patch);
    let (mut min, mut max) = ([f32::MAX; 3], [f32::MIN; 3]);
    for v in &mesh.vertices {
        for k in 0..3 {
            min[k] = min[k].min(v.position[k]);
            max[k] = max[k].max(v.position[k]);
        }
    }
    // Handle to spout tip along x (6.43 units: the curve stops short of the
    // 3.525 control point), 3.15 high, 4 deep, scaled by 1/3.
    let size = [max[0] - min[0], max[1] - min[1], max[2] - min[2]];
    assert!(
        (size[0] - 6.434 / 3.0).abs() < 0.01
            && (size[1] - 3.15 / 3.0).abs() < 0.01
            && (size[2] - 4.0 / 3.0).abs() < 0.01,
        "{size:?}"
    );
    // Lid knob on top (+Y), spout towards +X.
    let top = mesh.vertices.iter().max_by(|a, b| a.position[1].total_cmp(&b.position[1])).map(|v| v.position);
    // The bounding box is centred, so the knob axis sits 0.26/3 left of it.
    assert!(top.is_some_and(|p| (p[0] + 0.26 / 3.0).abs() < 0.01 && p[2].abs() < 0.01), "{top:?}");
}
