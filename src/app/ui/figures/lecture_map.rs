//! `lecture-map`: the lecture as one picture: four stages from the classic
//! lighting terms to nine SH numbers, each with the panels that teach it,
//! and what carries one stage to the next.

use super::{Action, Figure};
use eframe::egui;
use shlab_core::lesson::FigureId;
use shlab_core::model::Model;

/// (stage, its panels) in lecture order.
const STAGES: [(&str, &[&str]); 4] = [
    ("Local lighting", &["ambient + diffuse + Phong", "the illumination equation"]),
    ("Maps of the surroundings", &["reflection mapping", "environment mapping", "light probes", "bump mapping"]),
    ("Irradiance maps", &["E(n) = ∫ L max(0, n·ω) dω", "precomputed map", "the O(S·T) problem"]),
    (
        "Spherical harmonics",
        &[
            "basis and lobes",
            "E_lm = Â_l L_lm",
            "9 numbers: 25% / 8% / 1%",
            "cost, hard cases",
            "projection as sums",
            "E = n^T M n",
            "results, games",
        ],
    ),
];

/// What leads from each stage to the next.
const LINKS: [&str; 3] = ["light from everywhere", "blur by the clamped cosine", "too slow: 9 coefficients"];

pub struct LectureMap;

impl Figure for LectureMap {
    fn id(&self) -> FigureId {
        FigureId::new("lecture-map")
    }

    fn caption(&self) -> &'static str {
        include_str!("../../../../lessons/figures/lecture-map.md")
    }

    fn ui(&mut self, ui: &mut egui::Ui, _model: &Model) -> Option<Action> {
        let size = ui.available_size();
        let (rect, response) = ui.allocate_exact_size(size, egui::Sense::hover());
        let painter = ui.painter_at(rect);
        let visuals = ui.visuals();
        let font = crate::ui::style::small_font(ui);
        let gap = 28.0;
        let width = ((rect.width() - gap * 3.0) / 4.0).max(40.0);
        let colours = [
            egui::Color32::from_rgb(60, 140, 255),
            egui::Color32::from_rgb(70, 180, 90),
            egui::Color32::from_rgb(240, 150, 40),
            egui::Color32::from_rgb(200, 90, 200),
        ];
        for (k, (stage, panels)) in STAGES.iter().enumerate() {
            let x = rect.left() + k as f32 * (width + gap);
            let column =
                egui::Rect::from_min_size(egui::pos2(x, rect.top() + 4.0), egui::vec2(width, rect.height() - 8.0));
            painter.rect_stroke(column, 4.0, egui::Stroke::new(1.5, colours[k]), egui::StrokeKind::Inside);
            // One bullet a line where the column has the height for it;
            // else the panels run on, separated by " · " (presenter mode).
            let bullets = |sep: &str| {
                let mut text = format!("{}. {stage}\n", k + 1);
                for (i, p) in panels.iter().enumerate() {
                    text.push_str(&if sep == "\n" {
                        format!("\n• {p}")
                    } else if i == 0 {
                        format!("\n{p}")
                    } else {
                        format!("{sep}{p}")
                    });
                }
                text
            };
            let wrap = (width - 10.0).max(1.0);
            let mut galley = painter.layout(bullets("\n"), font.clone(), visuals.text_color(), wrap);
            if galley.size().y > column.height() - 10.0 - font.size * 2.5 {
                galley = painter.layout(bullets(" · "), font.clone(), visuals.text_color(), wrap);
            }
            painter.galley(column.min + egui::vec2(5.0, 5.0), galley, visuals.text_color());
            if let Some(link) = LINKS.get(k) {
                let y = column.center().y;
                let (from, to) = (egui::pos2(column.right() + 2.0, y), egui::pos2(column.right() + gap - 2.0, y));
                painter.arrow(from, to - from, egui::Stroke::new(2.0, visuals.text_color()));
                // What leads on, at the foot of the stage it leaves.
                let label =
                    painter.layout(format!("then: {link}"), font.clone(), visuals.weak_text_color(), width - 10.0);
                let at = egui::pos2(column.left() + 5.0, column.bottom() - 5.0 - label.size().y);
                painter.galley(at, label, visuals.weak_text_color());
            }
        }
        // Painted text is invisible to AccessKit: the map says itself.
        let said: Vec<String> = STAGES
            .iter()
            .enumerate()
            .map(|(k, (stage, panels))| format!("{}. {stage}: {}", k + 1, panels.join(", ")))
            .collect();
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Label, true, said.join("; ")));
        crate::ui::marks::place(ui, "lecture-map", response.rect);
        None
    }
}
