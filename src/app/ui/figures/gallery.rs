//! `sh-gallery`: Y_lm for l ≤ 4 on spheres seen as the viewport shows
//! them, orange > 0 and blue < 0.

use super::{Action, Figure};
use eframe::egui;
use shlab_core::lesson::FigureId;
use shlab_core::model::{Memo, Model};
use shlab_core::probe::{linear_to_srgb, world_to_probe};
use shlab_core::sh;

/// Bands shown, one row each.
const BANDS: usize = 4;

#[derive(Default)]
pub struct Gallery {
    /// (l, m, image) of every Y_lm; made once.
    images: Memo<(), Vec<(usize, i32, egui::TextureHandle)>>,
}

impl Figure for Gallery {
    fn id(&self) -> FigureId {
        FigureId::new("sh-gallery")
    }

    fn caption(&self) -> &'static str {
        include_str!("../../../../lessons/figures/sh-gallery.md")
    }

    fn counters(&self) -> Vec<(&'static str, usize)> {
        vec![("sh-gallery images", self.images.computed())]
    }

    fn ui(&mut self, ui: &mut egui::Ui, _: &Model) -> Option<Action> {
        let ctx = ui.ctx().clone();
        let images = self.images.get((), || {
            let mut out = Vec::new();
            for l in 0..=BANDS {
                for m in -(l as i32)..=l as i32 {
                    out.push((l, m, ctx.load_texture(format!("Y{l}{m}"), sphere_image(64, l, m), Default::default())));
                }
            }
            out
        });
        // Five rows of spheres (the widest, band 4, has nine) in the panel's
        // width and height, each with its label below.
        let spacing = ui.spacing().item_spacing;
        let label = ui.text_style_height(&egui::TextStyle::Small) + spacing.y;
        let columns = (2 * BANDS + 1) as f32;
        let by_width = (ui.available_width() - spacing.x * (columns - 1.0)) / columns;
        let rows = (BANDS + 1) as f32;
        let by_height = (ui.available_height() - rows * (label + spacing.y)) / rows;
        let size = by_width.min(by_height).max(1.0);
        for l in 0..=BANDS {
            ui.horizontal(|ui| {
                ui.add_space((BANDS - l) as f32 * (size + spacing.x) * 0.5);
                for (_, m, tex) in images.iter().filter(|(ll, _, _)| *ll == l) {
                    ui.vertical(|ui| {
                        ui.set_width(size);
                        ui.image((tex.id(), egui::vec2(size, size)));
                        // The label fits the sphere's width: "l,m" when it is narrow.
                        let text = if size > 60.0 { format!("l={l} m={m}") } else { format!("{l},{m}") };
                        ui.add(egui::Label::new(egui::RichText::new(text).small()).truncate());
                    });
                }
            });
        }
        None
    }
}

/// Y_lm on a sphere seen from 20° above and 35° to the right of the front
/// (world frame): no lobe points straight at the eye, so Y_1,1 (along the
/// world's z, the front) shows its two halves instead of one flat disc.
/// Orange > 0 and blue < 0, shaded for shape.
fn sphere_image(n: usize, l: usize, m: i32) -> egui::ColorImage {
    let (sp, cp) = 20f64.to_radians().sin_cos();
    let (sy, cy) = 35f64.to_radians().sin_cos();
    let mut values = vec![None; n * n];
    let mut max = 1e-300f64;
    for (k, v) in values.iter_mut().enumerate() {
        let x = 2.0 * ((k % n) as f64 + 0.5) / n as f64 - 1.0;
        let y = 1.0 - 2.0 * ((k / n) as f64 + 0.5) / n as f64;
        let r2 = x * x + y * y;
        if r2 < 1.0 {
            let z = (1.0 - r2).sqrt();
            // Camera pitched down by 20°: view (x, y, z) to world.
            let pitched = [x, y * cp + z * sp, -y * sp + z * cp];
            // Then turned about the up axis by the yaw.
            let world = [pitched[0] * cy + pitched[2] * sy, pitched[1], -pitched[0] * sy + pitched[2] * cy];
            let value = sh::y_lm(l, m, world_to_probe(world));
            max = max.max(value.abs());
            *v = Some((value, z));
        }
    }
    let mut rgba = Vec::with_capacity(n * n * 4);
    for v in values {
        match v {
            Some((value, z)) => {
                let shade = 0.35 + 0.65 * z as f32;
                let c = super::plot::signed(value / max).map(|c| (c * shade).max(0.04 * shade));
                rgba.extend(c.map(|c| (linear_to_srgb(c) * 255.0) as u8));
                rgba.push(255);
            }
            None => rgba.extend([0, 0, 0, 0]),
        }
    }
    egui::ColorImage::from_rgba_unmultiplied([n, n], &rgba)
}
