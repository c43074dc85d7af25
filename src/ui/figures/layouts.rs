//! `layouts`: one probe as equirect, angular map and cross, with the same
//! world directions marked in each and the brightest texel ringed.

use super::plot::{brightest_direction, probe_texture};
use super::{Action, Figure};
use crate::lesson::FigureId;
use crate::model::{Memo, Model, ProbeId};
use crate::probe::{Geometry, Layout, world_to_probe};
use eframe::egui;

/// The layouts drawn, with the size each is resampled to.
const LAYOUTS: [(Layout, usize); 3] = [(Layout::Equirect, 128), (Layout::Angular, 192), (Layout::HCross, 64)];

/// The resampled images and the brightest direction of one probe.
struct Images {
    layouts: Vec<(&'static str, egui::TextureHandle, Geometry)>,
    brightest: [f64; 3],
}

#[derive(Default)]
pub struct Layouts {
    images: Memo<ProbeId, Images>,
}

impl Figure for Layouts {
    fn id(&self) -> FigureId {
        FigureId::new("layouts")
    }

    fn caption(&self) -> &'static str {
        include_str!("../../../lessons/figures/layouts.md")
    }

    fn counters(&self) -> Vec<(&'static str, usize)> {
        vec![("layouts images", self.images.computed())]
    }

    fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Option<Action> {
        let ctx = ui.ctx().clone();
        let small = &model.probe().small;
        let exposure = model.scene.exposure;
        let images = self.images.get(model.probe_id(), || Images {
            layouts: LAYOUTS
                .iter()
                .map(|&(layout, n)| {
                    let p = small.resample(layout, n);
                    let tex = probe_texture(&ctx, &format!("layout-{}", layout.name()), &p, exposure);
                    (layout.name(), tex, p.geometry)
                })
                .collect(),
            brightest: brightest_direction(small),
        });
        let marks: [([f64; 3], &str); 6] = [
            (world_to_probe([0.0, 0.0, -1.0]), "fwd"),
            (world_to_probe([0.0, 0.0, 1.0]), "back"),
            (world_to_probe([1.0, 0.0, 0.0]), "right"),
            (world_to_probe([-1.0, 0.0, 0.0]), "left"),
            (world_to_probe([0.0, 1.0, 0.0]), "up"),
            (world_to_probe([0.0, -1.0, 0.0]), "down"),
        ];
        // At their natural aspects, in the rows that make them biggest.
        let aspects: Vec<f32> = images.layouts.iter().map(|(_, _, g)| g.width as f32 / g.height as f32).collect();
        let spacing = ui.spacing().item_spacing;
        let label = ui.text_style_height(&egui::TextStyle::Body) + spacing.y;
        let (columns, height) = super::plot::fit_rows(&aspects, label, ui.available_size(), spacing);
        for row in images.layouts.chunks(columns) {
            ui.horizontal_top(|ui| {
                for (name, tex, geometry) in row {
                    ui.vertical(|ui| {
                        let aspect = geometry.width as f32 / geometry.height as f32;
                        let r = ui.image((tex.id(), egui::vec2(height * aspect, height))).rect;
                        let at = |d: [f64; 3]| {
                            let p = geometry.direction_to_pixel(d);
                            r.min
                                + egui::vec2(
                                    p.x as f32 / geometry.width as f32 * r.width(),
                                    p.y as f32 / geometry.height as f32 * r.height(),
                                )
                        };
                        let painter = ui.painter();
                        for (d, label) in &marks {
                            let p = at(*d);
                            painter.circle(p, 3.0, egui::Color32::WHITE, egui::Stroke::new(1.0, egui::Color32::BLACK));
                            // A dark shadow keeps the label readable on a bright sky;
                            // in the image's right half the label sits left of its mark.
                            let (side, anchor) = if p.x > r.center().x {
                                (-1.0, egui::Align2::RIGHT_CENTER)
                            } else {
                                (1.0, egui::Align2::LEFT_CENTER)
                            };
                            for (offset, colour) in [
                                (egui::vec2(5.0, 1.0), egui::Color32::BLACK),
                                (egui::vec2(4.0, 0.0), egui::Color32::WHITE),
                            ] {
                                let font = crate::ui::style::small_font(ui);
                                let at = p + egui::vec2(side * offset.x, offset.y);
                                painter.text(at, anchor, *label, font, colour);
                            }
                        }
                        painter.circle_stroke(at(images.brightest), 6.0, egui::Stroke::new(2.0, egui::Color32::YELLOW));
                        ui.label(*name);
                    });
                }
            });
        }
        None
    }
}
