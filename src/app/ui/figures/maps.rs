//! Two figures of irradiance maps, indexed by the surface normal (equirect,
//! up at the top, shown as E/π):
//! - `irradiance-maps`: a directional source and its max(0, n·s) beside the
//!   probe and its irradiance by brute force;
//! - `precomputed-map`: the probe, the exact irradiance map (brute force)
//!   and the SH map at the current order.

use super::plot::{LINEAR, brightest_direction, color_image, irradiance_texture, probe_texture};
use super::{Action, Figure};
use eframe::egui;
use shlab_core::lesson::FigureId;
use shlab_core::model::{Memo, Model, Needs, ProbeId};
use shlab_core::probe::{Geometry, Layout};
use shlab_core::scene::ProbeRotation;
use shlab_core::sh::{self, Window};

/// Size of the maps drawn.
const MAP: (usize, usize) = (128, 64);

/// (probe, order, window, exact known, probe turn): what the images show.
type Key = (ProbeId, usize, Window, bool, ProbeRotation);

pub struct Maps {
    /// The directional-source figure, or the precomputed-map one.
    directional: bool,
    images: Memo<Key, Vec<(String, egui::TextureHandle)>>,
}

impl Maps {
    pub fn directional() -> Maps {
        Maps { directional: true, images: Memo::default() }
    }

    pub fn precomputed() -> Maps {
        Maps { directional: false, images: Memo::default() }
    }
}

impl Figure for Maps {
    fn id(&self) -> FigureId {
        FigureId::new(if self.directional { "irradiance-maps" } else { "precomputed-map" })
    }

    fn needs(&self) -> Needs {
        // Both show the brute force: "irradiance has almost no detail" must
        // not be shown with an SH map, which has none by construction.
        Needs { exact: true }
    }

    fn caption(&self) -> &'static str {
        if self.directional {
            include_str!("../../../../lessons/figures/irradiance-maps.md")
        } else {
            include_str!("../../../../lessons/figures/precomputed-map.md")
        }
    }

    fn counters(&self) -> Vec<(&'static str, usize)> {
        vec![(
            if self.directional { "irradiance-maps images" } else { "precomputed-map images" },
            self.images.computed(),
        )]
    }

    fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Option<Action> {
        let ctx = ui.ctx().clone();
        let state = model.probe();
        let scene = model.scene();
        let key = (model.probe_id(), scene.order, model.window(), state.exact.is_some(), scene.probe_rotation);
        let directional = self.directional;
        let images = self.images.get(key, || images(&ctx, model, directional));
        let waiting = state.exact.is_none() && !state.coefficients_only;
        let count = images.len() + waiting as usize;
        let spacing = ui.spacing().item_spacing;
        // Each map 2:1 with its label below (two lines at most), in as many
        // rows as make the maps biggest.
        let label = 2.0 * ui.text_style_height(&egui::TextStyle::Small) + spacing.y;
        let (columns, height) = super::plot::fit_rows(&vec![2.0; count], label, ui.available_size(), spacing);
        let size = egui::vec2(2.0 * height, height);
        let mut cells: Vec<(&str, Option<&egui::TextureHandle>)> =
            images.iter().map(|(label, tex)| (label.as_str(), Some(tex))).collect();
        if waiting {
            cells.push(("irradiance E (brute force)", None));
        }
        for row in cells.chunks(columns) {
            ui.horizontal_top(|ui| {
                for (label, tex) in row {
                    ui.vertical(|ui| {
                        ui.set_max_width(size.x);
                        match tex {
                            Some(tex) => {
                                ui.image((tex.id(), size));
                            }
                            // The brute force's map is still coming: hold its place.
                            None => {
                                super::plot::placeholder(ui, size, &super::plot::computing_text(model));
                            }
                        }
                        ui.label(egui::RichText::new(*label).small());
                    });
                }
            });
        }
        None
    }
}

fn images(ctx: &egui::Context, model: &Model, directional: bool) -> Vec<(String, egui::TextureHandle)> {
    let state = model.probe();
    let exposure = model.scene().exposure;
    let (w, h) = MAP;
    let mut images = Vec::new();
    if directional {
        // A directional source of the same power as the probe's mean, from its brightest direction.
        let s = brightest_direction(&state.small);
        let mean = sh::mean_value(&state.radiance);
        let source = Geometry::new(Layout::Equirect, w, h).direction_to_pixel(s);
        let (sx, sy) = (source.x as usize % w, (source.y as usize).min(h - 1));
        let dot = color_image(w, h, |k| {
            let (r, c) = (k / w, k % w);
            if r.abs_diff(sy) <= 1 && c.abs_diff(sx) <= 1 { [1.0; 3] } else { [0.0; 3] }
        });
        images.push(("directional source".to_string(), ctx.load_texture("dir-L", dot, LINEAR)));
        let lit = color_image(w, h, |k| {
            let n = shlab_core::reference::grid_normal(w, h, k / w, k % w);
            let c = (n[0] * s[0] + n[1] * s[1] + n[2] * s[2]).max(0.0);
            // E = E_0 max(0, n·s) with E_0 = 4π L̄ (the probe's power), shown as E/π.
            [(4.0 * mean * c) as f32 * exposure; 3]
        });
        images.push(("its irradiance: max(0, n·s)".to_string(), ctx.load_texture("dir-E", lit, LINEAR)));
    }
    // As the probe rotation turned it, like the viewport (the directional
    // figure explains the brute force on the probe as loaded).
    let turn = if directional { ProbeRotation::default() } else { model.scene().probe_rotation };
    let radiance = shlab_core::model::turned_equirect(&state.small, &turn, h);
    images.push(("natural illumination L (the probe)".to_string(), probe_texture(ctx, "nat-L", &radiance, exposure)));
    let exact = if directional { state.exact.as_ref() } else { model.turned_exact() };
    if let Some(exact) = exact {
        let label = "irradiance E (brute force)";
        images.push((label.to_string(), irradiance_texture(ctx, label, exact, exposure)));
    }
    if directional && state.exact.is_none() {
        images.push((
            "irradiance E (brute force): computing…".to_string(),
            probe_texture(ctx, "nat-wait", &radiance, 0.0),
        ));
    }
    if !directional {
        let order = model.scene().order;
        let e = sh::irradiance_coefficients(model.radiance(), order, &model.window());
        let map = shlab_core::reference::sh_irradiance(&e, w, h);
        let label = format!("irradiance E_{order} (SH, {} terms)", sh::coefficient_count(order));
        images.push((label.clone(), irradiance_texture(ctx, &label, &map, exposure)));
    }
    images
}
