//! `nine-terms`: the measured error at orders 0, 1, 2 beside the paper's
//! 25% / 8% / 1%.

use super::plot::{error_cells, table};
use super::{Action, Figure};
use eframe::egui;
use shlab_core::lesson::FigureId;
use shlab_core::model::{Memo, Model, Needs, ProbeId};
use shlab_core::reference::ErrorMetrics;
use shlab_core::sh;

/// The paper's figures for orders 0, 1, 2 (Ramamoorthi & Hanrahan 2001).
const PAPER: [(usize, &str); 3] = [(0, "25%"), (1, "8%"), (2, "1%")];

#[derive(Default)]
pub struct NineTerms {
    /// (probe, exact known) → errors at orders 0, 1, 2.
    errors: Memo<(ProbeId, bool), Vec<Option<ErrorMetrics>>>,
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
            table(ui, "nine table", &["L", "terms", "nrms", "max rel", "paper"], |ui| {
                for &(order, paper) in PAPER.iter() {
                    ui.label(order.to_string());
                    ui.label(sh::coefficient_count(order).to_string());
                    error_cells(ui, None);
                    ui.label(paper);
                    ui.end_row();
                }
            });
            return None;
        }
        let errors = self.errors.get((model.probe_id(), state.exact.is_some()), || {
            PAPER.iter().map(|&(order, _)| state.error(order, &sh::Window::None)).collect()
        });
        let mut action = None;
        ui.label(format!("RMS error of the irradiance against the correct image, {}:", state.probe.name));
        table(ui, "nine table", &["L", "terms", "nrms", "max rel", "paper", ""], |ui| {
            for (&(order, paper), e) in PAPER.iter().zip(errors) {
                ui.label(order.to_string());
                ui.label(sh::coefficient_count(order).to_string());
                error_cells(ui, e.as_ref());
                ui.label(paper);
                if ui.small_button("show").clicked() {
                    action = Some(Action::SetOrder(order));
                }
                ui.end_row();
            }
        });
        action
    }
}
