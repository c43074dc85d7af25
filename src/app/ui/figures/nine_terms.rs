//! `nine-terms`: the measured error at orders 0, 1, 2 beside the paper's
//! 25% / 8% / 1%.

use super::plot::{error_cells, table};
use super::{Action, Figure};
use eframe::egui;
use shlab_core::lesson::FigureId;
use shlab_core::model::measurements::max_error_of_total;
use shlab_core::model::{Memo, Model, Needs, ProbeId};
use shlab_core::reference::ErrorMetrics;
use shlab_core::sh;

/// The slide's "RMS error" for orders 0, 1, 2: measured by the authors on
/// their probe (the slide courtesy of Ravi Ramamoorthi), relative to the
/// correct image; the slide states no more of its definition.
const PAPER: [(usize, &str); 3] = [(0, "25%"), (1, "8%"), (2, "1%")];

/// The SH error at orders 0, 1, 2, each with its largest error over the
/// total light (the paper's 9% bound's measure).
type OrderErrors = Vec<(Option<ErrorMetrics>, f64)>;

#[derive(Default)]
pub struct NineTerms {
    /// (probe, exact known) → the errors at orders 0, 1, 2.
    errors: Memo<(ProbeId, bool), OrderErrors>,
}

impl Figure for NineTerms {
    fn id(&self) -> FigureId {
        FigureId::new("nine-terms")
    }

    fn needs(&self) -> Needs {
        Needs { exact: true }
    }

    fn caption(&self) -> &'static str {
        include_str!("../../../../lessons/figures/nine-terms.md")
    }

    fn counters(&self) -> Vec<(&'static str, usize)> {
        vec![("nine-terms errors", self.errors.computed())]
    }

    fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Option<Action> {
        let state = model.probe();
        if state.coefficients_only {
            ui.label("A coefficient table has no image to measure against: open a probe.");
            return None;
        }
        if state.exact.is_none() {
            // The table's place, with the paper's numbers already there.
            ui.label(super::plot::computing_text(model));
            table(ui, "nine table", &["L", "terms", "nrms", "max rel", "max err / ∫L", "slide"], |ui| {
                for &(order, paper) in PAPER.iter() {
                    ui.label(order.to_string());
                    ui.label(sh::coefficient_count(order).to_string());
                    error_cells(ui, None);
                    ui.label("…");
                    ui.label(paper);
                    ui.end_row();
                }
            });
            return None;
        }
        let errors = self.errors.get((model.probe_id(), state.exact.is_some()), || {
            let exact = state.exact.as_ref();
            PAPER
                .iter()
                .map(|&(order, _)| {
                    let of_total = exact
                        .map_or(f64::NAN, |map| max_error_of_total(&state.radiance, map, order, &sh::Window::None));
                    (state.error(order, &sh::Window::None), of_total)
                })
                .collect()
        });
        let mut action = None;
        ui.label(format!("RMS error of the irradiance against the correct image, {}:", state.probe.name));
        table(ui, "nine table", &["L", "terms", "nrms", "max rel", "max err / ∫L", "slide", ""], |ui| {
            for (&(order, paper), (e, of_total)) in PAPER.iter().zip(errors) {
                ui.label(order.to_string());
                ui.label(sh::coefficient_count(order).to_string());
                error_cells(ui, e.as_ref());
                ui.label(format!("{:.1}%", 100.0 * of_total));
                ui.label(paper);
                if ui.small_button("show").clicked() {
                    action = Some(Action::SetOrder(order));
                }
                ui.end_row();
            }
        });
        ui.label(
            egui::RichText::new(
                "nrms and max rel are relative to E; max err / ∫L is relative to the total light, the paper's \
                 measure for its bound: at order 2, for any lighting, at most 3/32 = 9.4%.",
            )
            .small(),
        );
        action
    }
}
