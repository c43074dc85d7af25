//! `layouts`: one probe as equirect, angular map and cross, with the same
//! world directions marked in each and the brightest texel ringed.

use super::plot::{brightest_direction, probe_texture};
use super::{Action, Figure};
use eframe::egui;
use shlab_core::lesson::FigureId;
use shlab_core::model::{Memo, Model, ProbeId};
use shlab_core::probe::{Geometry, Layout, world_to_probe};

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
        include_str!("../../../../lessons/figures/layouts.md")
    }

    fn counters(&self) -> Vec<(&'static str, usize)> {
        vec![("layouts images", self.images.computed())]
    }

    fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Option<Action> {
        let ctx = ui.ctx().clone();
        let small = &model.probe().small;
        let exposure = model.scene().exposure;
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
        // Labels may leave their image (a small one is crowded), not the figure.
        let area = ui.available_rect_before_wrap();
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
                        let font = crate::ui::style::small_font(ui);
                        let points: Vec<egui::Pos2> = marks.iter().map(|(d, _)| at(*d)).collect();
                        let mut taken: Vec<egui::Rect> = Vec::new();
                        for (p, (_, label)) in points.iter().zip(&marks) {
                            painter.circle(*p, 3.0, egui::Color32::WHITE, egui::Stroke::new(1.0, egui::Color32::BLACK));
                            let size =
                                painter.layout_no_wrap(label.to_string(), font.clone(), egui::Color32::WHITE).size();
                            let rect = label_rect(*p, size, r, area, &points, &taken);
                            taken.push(rect);
                            // A dark shadow keeps the label readable on a bright sky.
                            for (offset, colour) in
                                [(egui::vec2(1.0, 1.0), egui::Color32::BLACK), (egui::Vec2::ZERO, egui::Color32::WHITE)]
                            {
                                let at = rect.left_top() + offset;
                                painter.text(at, egui::Align2::LEFT_TOP, *label, font.clone(), colour);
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

/// Gap (points) between a mark and its label, and between two labels.
const LABEL_GAP: f32 = 4.0;

/// Where a mark's label goes: beside it on the side facing the image's
/// centre, else on the other side, above, below, or a line or two higher
/// or lower: the first place that touches no label placed before and
/// covers no mark, inside the image if it can be, else inside `area` (the
/// figure's). On the small cross the faces' marks sit one face (a few dozen
/// points) apart, closer than two labels are wide, so labels alternate.
fn label_rect(
    mark: egui::Pos2,
    size: egui::Vec2,
    image: egui::Rect,
    area: egui::Rect,
    marks: &[egui::Pos2],
    taken: &[egui::Rect],
) -> egui::Rect {
    let (w, h) = (size.x, size.y);
    let at = |dx: f32, dy: f32| egui::Rect::from_min_size(mark + egui::vec2(dx, dy), size);
    let (right, left) = (LABEL_GAP, -LABEL_GAP - w);
    let (near, far) = if mark.x > image.center().x { (left, right) } else { (right, left) };
    let line = h + LABEL_GAP;
    // Beside (near side first), above and below, then one and two lines
    // higher or lower on either side.
    let mut candidates =
        vec![at(near, -h / 2.0), at(far, -h / 2.0), at(-w / 2.0, -LABEL_GAP - h), at(-w / 2.0, LABEL_GAP)];
    for k in [1.0, 2.0] {
        for dy in [-k * line, k * line] {
            candidates.extend([at(near, -h / 2.0 + dy), at(far, -h / 2.0 + dy)]);
        }
        candidates.extend([at(-w / 2.0, -LABEL_GAP - h - k * line), at(-w / 2.0, LABEL_GAP + k * line)]);
    }
    // How much a place overlaps what is there (0: clear).
    let overlap = |r: &egui::Rect| {
        let grown = r.expand(LABEL_GAP / 2.0);
        let labels: f32 = taken.iter().map(|t| t.intersect(grown)).filter(|i| i.is_positive()).map(|i| i.area()).sum();
        let covered = marks.iter().filter(|m| **m != mark && grown.expand(3.0).contains(**m)).count();
        labels + 100.0 * covered as f32
    };
    let clear = |r: &&egui::Rect| overlap(r) == 0.0;
    candidates
        .iter()
        .filter(|r| image.contains_rect(**r))
        .find(clear)
        .or_else(|| candidates.iter().filter(|r| area.contains_rect(**r)).find(clear))
        .or_else(|| {
            let inside = candidates.iter().filter(|r| area.contains_rect(**r));
            inside.min_by(|a, b| overlap(a).total_cmp(&overlap(b)))
        })
        .copied()
        .unwrap_or(candidates[0])
}
