//! The live figures lessons show beside the viewport, one per name in
//! [`crate::lesson::FIGURES`]: what a slide draws, computed from the loaded
//! probe (or from the SH basis itself) and redrawn when it changes.
//!
//! Figures draw; the numbers come from `sh`, `project`, `reference` and
//! `lab`. Anything that takes longer than a frame is a [`Stepped`]
//! measurement: on a worker thread natively, one step per frame in the
//! browser.

use crate::lab::{self, BruteForcePoint, OrderCost, ProbeState};
use crate::probe::{Geometry, Layout, Probe, linear_to_srgb, world_to_probe};
use crate::scene::{MAX_ORDER, Scene};
use crate::sh::{self, WindowKind};
use eframe::egui;
use egui_plot::{Bar, BarChart, HLine, Legend, Line, Plot, PlotPoints, Points};
use std::sync::{Arc, Mutex};

/// What a figure asks the app to do.
#[derive(Debug, PartialEq)]
pub(super) enum Action {
    SetOrder(usize),
    OpenProbe(String),
}

/// What a figure reads from the app.
pub(super) struct View<'a> {
    pub state: &'a ProbeState,
    pub generation: usize,
    pub scene: &'a Scene,
    pub window_choice: WindowKind,
    /// The app is loading a probe or running the brute force: timings
    /// taken now would measure the contention, so measurements wait.
    pub busy: bool,
}

/// Figures that compare with the brute force: the app computes it while
/// one of them is shown, as it does for the exact and error views.
pub(super) fn needs_exact(figure: &str) -> bool {
    matches!(figure, "order-cost" | "nine-terms" | "hard-cases" | "results" | "precomputed-map")
}

/// Work split into steps: natively all run in order on a worker thread; in
/// the browser (no threads) one step runs per frame.
struct Stepped<R> {
    results: Arc<Mutex<Vec<R>>>,
    total: usize,
    #[cfg(target_arch = "wasm32")]
    steps: std::collections::VecDeque<Step<R>>,
}

type Step<R> = Box<dyn FnOnce() -> R + Send>;

impl<R: Clone + Send + 'static> Stepped<R> {
    fn start(ctx: &egui::Context, steps: Vec<Step<R>>) -> Self {
        let results = Arc::new(Mutex::new(Vec::new()));
        let total = steps.len();
        #[cfg(not(target_arch = "wasm32"))]
        {
            let (out, ctx) = (results.clone(), ctx.clone());
            std::thread::spawn(move || {
                for step in steps {
                    let r = step();
                    out.lock().unwrap_or_else(|e| e.into_inner()).push(r);
                    ctx.request_repaint();
                }
            });
            Stepped { results, total }
        }
        #[cfg(target_arch = "wasm32")]
        {
            ctx.request_repaint();
            Stepped { results, total, steps: steps.into() }
        }
    }

    /// In the browser, runs the next step; natively the thread does.
    fn poll(&mut self, ctx: &egui::Context) {
        #[cfg(target_arch = "wasm32")]
        if let Some(step) = self.steps.pop_front() {
            let r = step();
            self.results.lock().unwrap_or_else(|e| e.into_inner()).push(r);
            ctx.request_repaint();
        }
        #[cfg(not(target_arch = "wasm32"))]
        let _ = ctx;
    }

    fn results(&self) -> Vec<R> {
        self.results.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }

    fn fraction(&self) -> f32 {
        self.results().len() as f32 / self.total.max(1) as f32
    }

    fn done(&self) -> bool {
        self.results().len() >= self.total
    }
}

/// A stepped measurement in `slot`, (re)started when `key` changes and the
/// app is idle (timings taken while it loads or sums would measure that),
/// shown with its caption, progress and a "measure again" button. Returns
/// the results so far, or None while it waits to start.
fn measurement<K: PartialEq, R: Clone + Send + 'static>(
    slot: &mut Option<(K, Stepped<R>)>,
    ui: &mut egui::Ui,
    ctx: &egui::Context,
    view: &View,
    key: K,
    caption: &str,
    steps: impl FnOnce() -> Vec<Step<R>>,
) -> Option<Vec<R>> {
    if slot.as_ref().is_none_or(|(k, _)| *k != key) {
        if view.busy {
            ui.label("Waiting for the app's own work to finish before timing anything…");
            return None;
        }
        *slot = Some((key, Stepped::start(ctx, steps())));
    }
    let (_, job) = slot.as_mut()?;
    job.poll(ctx);
    let results = job.results();
    let done = job.done();
    let fraction = job.fraction();
    let mut again = false;
    ui.horizontal_wrapped(|ui| {
        ui.label(caption);
        again = done && ui.button("measure again").clicked();
    });
    if !done {
        ui.add(egui::ProgressBar::new(fraction).text("measuring").show_percentage());
    }
    if again {
        *slot = None;
    }
    Some(results)
}

/// The projection figure's state: which Y_lm, on which probe, how far the
/// sum has run.
struct ProjectionFigure {
    key: (usize, usize, i32),
    images: [egui::TextureHandle; 3],
    partial: Vec<[f64; 3]>,
    rows_shown: f32,
}

/// One row of the results table.
#[derive(Clone, Debug)]
struct ResultRow {
    probe: String,
    /// nrms (channel mean) at orders 0, 1, 2, 4.
    nrms: [f64; 4],
    brute_seconds: f64,
    texels: usize,
}

const RESULT_ORDERS: [usize; 4] = [0, 1, 2, 4];

impl ResultRow {
    fn of(state: &ProbeState) -> Option<ResultRow> {
        let nrms = RESULT_ORDERS.map(|o| state.error(o, &sh::Window::None).map_or(f64::NAN, |e| e.nrms[3]));
        state.exact.is_some().then(|| ResultRow {
            probe: state.probe.name.clone(),
            nrms,
            brute_seconds: state.exact_seconds,
            texels: state.exact_texels,
        })
    }
}

/// What several figures read of the probe, once per probe rather than per
/// frame or per slider move.
struct Digest {
    generation: usize,
    /// The state's area-averaged copy (shared): what figures draw and sum.
    small: Arc<Probe>,
    /// Direction (probe frame) of the brightest texel of that copy.
    brightest: [f64; 3],
}

/// The digest of `view`'s probe, made when the probe changed.
fn digest<'a>(cache: &'a mut Option<Digest>, view: &View) -> &'a Digest {
    if cache.as_ref().is_none_or(|d| d.generation != view.generation) {
        let small = view.state.small.clone();
        *cache = Some(Digest { generation: view.generation, brightest: brightest_direction(&small), small });
    }
    cache.as_ref().expect("just made")
}

/// A value with the key it was made for.
type Cached<K, V> = Option<(K, V)>;

/// The lobe plot of one Y_lm.
struct Lobe {
    positive: Vec<[f64; 2]>,
    negative: Vec<[f64; 2]>,
    sign_changes: usize,
}

/// An image with its caption and what else drawing it needs.
type Captioned<T> = (String, egui::TextureHandle, T);
/// (figure, probe generation, order, window, exact known): what the maps show.
type MapsKey = (&'static str, usize, usize, sh::Window, bool);

/// Caches and running measurements of every figure.
#[derive(Default)]
pub(super) struct Figures {
    digest: Option<Digest>,
    gallery: Option<Vec<(usize, i32, egui::TextureHandle)>>,
    lobe: (usize, i32),
    /// (l, m) → the lobe's points (Y ≥ 0, Y < 0) and its sign changes.
    lobe_points: Cached<(usize, i32), Lobe>,
    bands_log: bool,
    projection_lm: (usize, i32),
    projection: Option<ProjectionFigure>,
    playing: bool,
    layouts: Option<(usize, Vec<Captioned<Geometry>>)>,
    /// (figure, generation, order, window, exact known) → images.
    maps: Option<(MapsKey, Vec<Captioned<()>>)>,
    order_cost: Option<((usize, WindowKind, bool), Stepped<OrderCost>)>,
    brute: Option<(usize, Stepped<BruteForcePoint>)>,
    results: Vec<ResultRow>,
    /// Probe generation whose row is in `results`.
    remembered: Option<usize>,
    result_images: Option<(usize, [(&'static str, egui::TextureHandle); 2])>,
    bundled: Option<Stepped<Result<ResultRow, String>>>,
    /// (generation, order, exact known) → every window's row.
    windows: Cached<(usize, usize, bool), Vec<lab::WindowRow>>,
    /// (generation, exact known) → errors at orders 0, 1, 2.
    nine: Cached<(usize, bool), Vec<Option<crate::reference::ErrorMetrics>>>,
}

impl std::fmt::Debug for Figures {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Figures").finish_non_exhaustive()
    }
}

impl Figures {
    /// Draws figure `name`; returns what it asks the app to do.
    pub(super) fn show(&mut self, ui: &mut egui::Ui, name: &str, view: &View) -> Option<Action> {
        let ctx = ui.ctx().clone();
        if view.state.exact.is_some() && self.remembered != Some(view.generation) {
            self.remember_result(view.state);
            self.remembered = Some(view.generation);
        }
        egui::ScrollArea::vertical()
            .auto_shrink([false, false])
            .show(ui, |ui| match name {
                "sh-gallery" => {
                    self.gallery(ui);
                    None
                }
                "sh-lobes" => {
                    self.lobes(ui);
                    None
                }
                "bands" => {
                    self.bands(ui, view);
                    None
                }
                "lambert-filter" => {
                    lambert(ui, view);
                    None
                }
                "projection" => {
                    self.projection(ui, &ctx, view);
                    None
                }
                "layouts" => {
                    self.layouts(ui, view);
                    None
                }
                "irradiance-maps" | "precomputed-map" => {
                    self.maps(ui, name, view);
                    None
                }
                "brute-force-cost" => {
                    self.brute_force_cost(ui, &ctx, view);
                    None
                }
                "order-cost" => {
                    self.order_cost(ui, &ctx, view);
                    None
                }
                "nine-terms" => self.nine_terms(ui, view),
                "hard-cases" => self.hard_cases(ui, view),
                "results" => self.results(ui, &ctx, view),
                "matrices" => {
                    matrices(ui, view.state, &view.scene.window);
                    None
                }
                other => {
                    ui.label(format!("no figure '{other}'"));
                    None
                }
            })
            .inner
    }

    fn remember_result(&mut self, state: &ProbeState) {
        if let Some(row) = ResultRow::of(state) {
            self.results.retain(|r| r.probe != row.probe);
            self.results.push(row);
        }
    }

    fn gallery(&mut self, ui: &mut egui::Ui) {
        ui.label(
            "Y_lm(θ, φ) = K_lm P_l^|m|(cos θ) · { √2 cos mφ (m > 0), 1 (m = 0), √2 sin |m|φ (m < 0) },   \
             K_lm = √((2l+1)(l−|m|)! / (4π (l+|m|)!))",
        );
        ui.label(
            egui::RichText::new(
                "Real SH with z up and no Condon–Shortley phase: the real and imaginary parts of the slide's \
                 complex K_lm e^{imφ} P_l^m. Orange > 0, blue < 0; each sphere is seen from the front, a little \
                 from above.",
            )
            .small(),
        );
        let ctx = ui.ctx().clone();
        let images = self.gallery.get_or_insert_with(|| {
            let mut out = Vec::new();
            for l in 0..=4usize {
                for m in -(l as i32)..=l as i32 {
                    out.push((l, m, ctx.load_texture(format!("Y{l}{m}"), sphere_image(64, l, m), Default::default())));
                }
            }
            out
        });
        // Five rows of spheres in the height the panel has.
        let size = ((ui.available_height() - 10.0) / 5.0 - 22.0).clamp(36.0, 96.0);
        for l in 0..=4usize {
            ui.horizontal(|ui| {
                ui.add_space((4 - l) as f32 * (size + 8.0) * 0.5);
                for (_, m, tex) in images.iter().filter(|(ll, _, _)| *ll == l) {
                    ui.vertical(|ui| {
                        ui.image((tex.id(), egui::vec2(size, size)));
                        ui.label(egui::RichText::new(format!("l={l} m={m}")).small());
                    });
                }
            });
        }
    }

    fn lobes(&mut self, ui: &mut egui::Ui) {
        let (l, m) = &mut self.lobe;
        ui.horizontal(|ui| {
            ui.add(egui::Slider::new(l, 0..=6).text("l"));
            let li = *l as i32;
            *m = (*m).clamp(-li, li);
            ui.add(egui::Slider::new(m, -li..=li).text("m"));
        });
        let (l, m) = (*l, *m);
        // The plane through the up axis where the lobe is largest: φ = 0 for
        // cos mφ, φ = π/(2|m|) for sin |m|φ.
        let phi0 = if m < 0 { std::f64::consts::PI / (2.0 * m.unsigned_abs() as f64) } else { 0.0 };
        if self.lobe_points.as_ref().is_none_or(|(k, _)| *k != (l, m)) {
            let basis = sh::ShBasis::<f64>::new(l);
            let mut y = vec![0.0; basis.len()];
            let (mut positive, mut negative, mut changes) = (Vec::new(), Vec::new(), 0);
            let mut last_sign = 0.0f64;
            for i in 0..1440 {
                let t = std::f64::consts::TAU * i as f64 / 1440.0;
                basis.eval([t.sin() * phi0.cos(), t.sin() * phi0.sin(), t.cos()], &mut y);
                let v = y[sh::index(l, m)];
                let p = [v.abs() * t.sin(), v.abs() * t.cos()];
                if v >= 0.0 {
                    positive.push(p)
                } else {
                    negative.push(p)
                }
                // Sign changes around the closed loop (zeros at the poles skipped).
                if v.abs() > 1e-9 {
                    if last_sign != 0.0 && v.signum() != last_sign {
                        changes += 1;
                    }
                    last_sign = v.signum();
                }
            }
            self.lobe_points = Some(((l, m), Lobe { positive, negative, sign_changes: changes }));
        }
        let Some((_, lobe)) = &self.lobe_points else { return };
        let (positive, negative, changes) = (lobe.positive.clone(), lobe.negative.clone(), lobe.sign_changes);
        ui.label(format!(
            "|Y_{l}^{m}| as the distance from the centre, in the vertical plane at φ = {:.0}° (up is z): its sign \
             changes {changes} times on the way round.",
            phi0.to_degrees(),
        ));
        Plot::new("lobes").data_aspect(1.0).height(ui.available_height().max(220.0)).legend(Legend::default()).show(
            ui,
            |p| {
                p.points(Points::new("Y > 0", PlotPoints::from(positive)).color(ORANGE).radius(1.5));
                p.points(Points::new("Y < 0", PlotPoints::from(negative)).color(BLUE).radius(1.5));
            },
        );
    }

    fn bands(&mut self, ui: &mut egui::Ui, view: &View) {
        const BANDS: usize = 8;
        let radiance = sh::windowed(&view.state.radiance, BANDS, &sh::Window::None);
        let irradiance = sh::irradiance_coefficients(&view.state.radiance, BANDS, &sh::Window::None);
        // Per band √(Σ_m c²) (mean of R, G, B), relative to band 0.
        let norm = |c: &[[f64; 3]]| -> Vec<f64> {
            let n: Vec<f64> = sh::band_energies(c).iter().map(|e| ((e[0] + e[1] + e[2]) / 3.0).sqrt()).collect();
            let first = n.first().copied().unwrap_or(1.0).max(1e-300);
            n.iter().map(|v| v / first).collect()
        };
        let (l_norm, e_norm): (Vec<f64>, Vec<f64>) = (norm(&radiance), norm(&irradiance));
        let e_total: f64 = e_norm.iter().map(|v| v * v).sum();
        let e_low: f64 = e_norm.iter().take(3).map(|v| v * v).sum();
        ui.label(format!(
            "E_lm = Â_l L_lm. Bars: |L_l| and |E_l| = √(Σ_m ·²) per band for {}, each relative to its band 0. \
             Bands 0–2 hold {:.3}% of the irradiance's energy (odd bands above 1 are exactly 0).",
            view.state.probe.name,
            100.0 * e_low / e_total.max(1e-300)
        ));
        ui.checkbox(&mut self.bands_log, "log scale");
        let log = self.bands_log;
        let value = |v: f64| if log { v.max(1e-12).log10() } else { v };
        let bars = |values: &[f64], offset: f64| -> Vec<Bar> {
            values.iter().enumerate().map(|(l, &v)| Bar::new(l as f64 + offset, value(v)).width(0.38)).collect()
        };
        Plot::new("bands")
            .height(ui.available_height().max(200.0))
            .legend(Legend::default())
            .x_axis_label("band l")
            .y_axis_label(if log { "log10 of |·| / band 0" } else { "|·| / band 0" })
            .show(ui, |p| {
                p.bar_chart(BarChart::new("radiance |L_l|", bars(&l_norm, -0.2)).color(ORANGE));
                p.bar_chart(BarChart::new("irradiance |E_l|", bars(&e_norm, 0.2)).color(BLUE));
            });
    }

    fn projection(&mut self, ui: &mut egui::Ui, ctx: &egui::Context, view: &View) {
        let (l, m) = &mut self.projection_lm;
        ui.horizontal(|ui| {
            ui.add(egui::Slider::new(l, 0..=4).text("l"));
            let li = *l as i32;
            *m = (*m).clamp(-li, li);
            ui.add(egui::Slider::new(m, -li..=li).text("m"));
            if ui.button(if self.playing { "pause" } else { "sum row by row" }).clicked() {
                self.playing = !self.playing;
                if let Some(p) = self.projection.as_mut()
                    && p.rows_shown as usize >= p.partial.len()
                {
                    p.rows_shown = 0.0;
                }
            }
        });
        let (l, m) = self.projection_lm;
        let key = (view.generation, l, m);
        if self.projection.as_ref().is_none_or(|p| p.key != key) {
            let small = digest(&mut self.digest, view).small.downsampled_to(PROJECTION_TEXELS);
            let weights = crate::project::weight_image(&small, l, m);
            let partial = crate::project::row_partial_sums(&small, &weights);
            let max_w = weights.iter().fold(0.0f64, |a, w| a.max(w.abs())).max(1e-300);
            let products: Vec<f64> =
                weights.iter().zip(&small.pixels).map(|(w, t)| w * (t[0] + t[1] + t[2]) as f64 / 3.0).collect();
            let max_p = products.iter().fold(0.0f64, |a, w| a.max(w.abs())).max(1e-300);
            let (w, h) = (small.width(), small.height());
            let exposure = view.scene.exposure;
            let images = [
                ctx.load_texture("proj-L", color_image(w, h, |k| small.pixels[k].map(|v| v * exposure)), LINEAR),
                ctx.load_texture("proj-w", color_image(w, h, |k| signed(weights[k] / max_w)), LINEAR),
                ctx.load_texture("proj-Lw", color_image(w, h, |k| signed(products[k] / max_p)), LINEAR),
            ];
            let rows = partial.len() as f32;
            self.projection = Some(ProjectionFigure { key, images, partial, rows_shown: rows });
        }
        let Some(fig) = self.projection.as_mut() else { return };
        let rows = fig.partial.len();
        if self.playing {
            fig.rows_shown += ui.input(|i| i.stable_dt).min(0.1) * rows as f32 / 4.0;
            if fig.rows_shown as usize >= rows {
                fig.rows_shown = rows as f32;
                self.playing = false;
            }
            ctx.request_repaint();
        }
        let shown = (fig.rows_shown as usize).clamp(1, rows);
        let mean = |c: [f64; 3]| (c[0] + c[1] + c[2]) / 3.0;
        let sum = mean(fig.partial[shown - 1]);
        let full = mean(view.state.radiance.get(sh::index(l, m)).copied().unwrap_or([0.0; 3]));
        ui.label(format!(
            "L_{l}^{m} = Σ L(pixel) · Y_{l}^{m}(pixel) · Δω(pixel) over every pixel of the whole sphere \
             (θ ∈ [0, π], not the slide's [0, π/2]). After {shown} of {rows} rows: {sum:.5}; the full-resolution \
             projection gives {full:.5}."
        ));
        let size = ui.available_width().min(900.0) / 3.0 - 8.0;
        let (w, h) = (fig.images[0].size()[0] as f32, fig.images[0].size()[1] as f32);
        let img = egui::vec2(size, size * h / w);
        ui.horizontal(|ui| {
            for (tex, caption) in fig.images.iter().zip(["L(pixel)", "Y_lm · Δω (weight)", "L · Y_lm · Δω"]) {
                ui.vertical(|ui| {
                    let r = ui.image((tex.id(), img)).rect;
                    // The rows summed so far.
                    let y = r.top() + r.height() * shown as f32 / rows as f32;
                    ui.painter().hline(r.x_range(), y, egui::Stroke::new(1.5, egui::Color32::WHITE));
                    ui.label(egui::RichText::new(caption).small());
                });
            }
        });
        let points: Vec<[f64; 2]> =
            fig.partial.iter().take(shown).enumerate().map(|(r, c)| [r as f64, mean(*c)]).collect();
        Plot::new("partial sum")
            .height(ui.available_height().max(140.0))
            .legend(Legend::default())
            .x_axis_label("rows summed")
            .include_x(rows as f64)
            .show(ui, |p| {
                p.line(Line::new("running sum", PlotPoints::from(points)).color(ORANGE));
                p.hline(HLine::new("full-resolution L_lm", full).color(BLUE));
            });
    }

    fn layouts(&mut self, ui: &mut egui::Ui, view: &View) {
        let ctx = ui.ctx().clone();
        let brightest = digest(&mut self.digest, view).brightest;
        if self.layouts.as_ref().is_none_or(|(g, _)| *g != view.generation) {
            let small = &digest(&mut self.digest, view).small;
            let exposure = view.scene.exposure;
            let images = [(Layout::Equirect, 128), (Layout::Angular, 192), (Layout::HCross, 64)]
                .into_iter()
                .map(|(layout, n)| {
                    let p = small.resample(layout, n);
                    let tex = ctx.load_texture(
                        format!("layout-{}", layout.name()),
                        color_image(p.width(), p.height(), |k| p.pixels[k].map(|v| v * exposure)),
                        LINEAR,
                    );
                    (layout.name().to_string(), tex, p.geometry)
                })
                .collect();
            self.layouts = Some((view.generation, images));
        }
        let Some((_, images)) = &self.layouts else { return };
        ui.label(
            "One probe, three layouts: each pixel is a direction. The markers are the same world directions in \
             each (forward is −z, up is +y); the yellow ring is the brightest texel.",
        );
        let marks: Vec<([f64; 3], &str)> = vec![
            (world_to_probe([0.0, 0.0, -1.0]), "fwd"),
            (world_to_probe([0.0, 0.0, 1.0]), "back"),
            (world_to_probe([1.0, 0.0, 0.0]), "right"),
            (world_to_probe([-1.0, 0.0, 0.0]), "left"),
            (world_to_probe([0.0, 1.0, 0.0]), "up"),
            (world_to_probe([0.0, -1.0, 0.0]), "down"),
        ];
        // All three side by side in the panel's width.
        let aspects: f32 = images.iter().map(|(_, _, g)| g.width as f32 / g.height as f32).sum();
        let height = ((ui.available_width() - 40.0) / aspects).min(ui.available_height() - 30.0).clamp(60.0, 320.0);
        ui.horizontal(|ui| {
            for (name, tex, geometry) in images {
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
                        // A dark shadow keeps the label readable on a bright sky.
                        for (offset, colour) in
                            [(egui::vec2(5.0, 1.0), egui::Color32::BLACK), (egui::vec2(4.0, 0.0), egui::Color32::WHITE)]
                        {
                            painter.text(
                                p + offset,
                                egui::Align2::LEFT_CENTER,
                                *label,
                                egui::FontId::proportional(11.0),
                                colour,
                            );
                        }
                    }
                    painter.circle_stroke(at(brightest), 6.0, egui::Stroke::new(2.0, egui::Color32::YELLOW));
                    ui.label(name.as_str());
                });
            }
        });
    }

    fn maps(&mut self, ui: &mut egui::Ui, name: &str, view: &View) {
        let state = view.state;
        let figure: &'static str = if name == "precomputed-map" { "precomputed-map" } else { "irradiance-maps" };
        let key = (figure, view.generation, view.scene.order, view.scene.window, state.exact.is_some());
        let ctx = ui.ctx().clone();
        if self.maps.as_ref().is_none_or(|(k, _)| *k != key) {
            let exposure = view.scene.exposure;
            let (w, h) = (128, 64);
            let d = digest(&mut self.digest, view);
            let (radiance, s) = (d.small.resample(Layout::Equirect, 64), d.brightest);
            let irradiance_tex = |label: &str, map: &crate::reference::IrradianceMap| {
                let img = color_image(map.width, map.height, |k| {
                    map.values[k].map(|v| (v / std::f64::consts::PI) as f32 * exposure)
                });
                (label.to_string(), ctx.load_texture(label, img, LINEAR), ())
            };
            let mut images = Vec::new();
            if figure == "irradiance-maps" {
                // A directional source of the same power as the probe's mean, from its brightest direction.
                let mean = sh::mean_value(&state.radiance);
                let g = Geometry::new(Layout::Equirect, w, h);
                let source = g.direction_to_pixel(s);
                let (sx, sy) = (source.x as usize % w, (source.y as usize).min(h - 1));
                let dot_image = color_image(w, h, |k| {
                    let (r, c) = (k / w, k % w);
                    if r.abs_diff(sy) <= 1 && c.abs_diff(sx) <= 1 { [1.0; 3] } else { [0.0; 3] }
                });
                images.push(("directional source".to_string(), ctx.load_texture("dir-L", dot_image, LINEAR), ()));
                let lit = color_image(w, h, |k| {
                    let n = crate::reference::grid_normal(w, h, k / w, k % w);
                    let c = (n[0] * s[0] + n[1] * s[1] + n[2] * s[2]).max(0.0);
                    // E = E_0 max(0, n·s) with E_0 = 4π L̄ (the probe's power), shown as E/π.
                    [(4.0 * mean * c) as f32 * exposure; 3]
                });
                images.push(("its irradiance: max(0, n·s)".to_string(), ctx.load_texture("dir-E", lit, LINEAR), ()));
            }
            images.push((
                "natural illumination L (the probe)".to_string(),
                ctx.load_texture(
                    "nat-L",
                    color_image(radiance.width(), radiance.height(), |k| radiance.pixels[k].map(|v| v * exposure)),
                    LINEAR,
                ),
                (),
            ));
            if let Some(exact) = &state.exact {
                images.push(irradiance_tex("irradiance E (brute force)", exact));
            }
            if figure == "precomputed-map" || state.exact.is_none() {
                let e = sh::irradiance_coefficients(&state.radiance, view.scene.order, &view.scene.window);
                let map = crate::reference::sh_irradiance(&e, w, h);
                images.push(irradiance_tex(
                    &format!(
                        "irradiance E_{} (SH, {} terms)",
                        view.scene.order,
                        sh::coefficient_count(view.scene.order)
                    ),
                    &map,
                ));
            }
            self.maps = Some((key, images));
        }
        let Some((_, images)) = &self.maps else { return };
        ui.label(if figure == "irradiance-maps" {
            "A directional source lights a diffuse surface by max(0, n·s): one bright lobe. Natural illumination \
             comes from everywhere, and its irradiance map is the radiance blurred by the clamped cosine. \
             Both maps are indexed by the surface normal (equirect, up at the top); shown as E/π."
        } else {
            "The irradiance environment map E(n) is computed once per probe and looked up by the normal at \
             render time. Exact (every texel for every normal, O(S·T)) beside the SH map at the current order."
        });
        let n = images.len().max(1) as f32;
        let width = ((ui.available_width() - 12.0 * n) / n).clamp(80.0, 360.0);
        ui.horizontal_wrapped(|ui| {
            for (label, tex, ()) in images {
                ui.vertical(|ui| {
                    ui.image((tex.id(), egui::vec2(width, width / 2.0)));
                    ui.label(egui::RichText::new(label).small());
                });
            }
        });
    }

    fn brute_force_cost(&mut self, ui: &mut egui::Ui, ctx: &egui::Context, view: &View) {
        let generation = view.generation;
        if view.state.coefficients_only {
            ui.label("A coefficient-only preset has no probe to sum over: open a probe.");
            return;
        }
        let caption = format!(
            "T = {}×{} normals fixed; S grows. Brute force: every texel for every normal. SH: project to 9 \
             coefficients, then evaluate T normals. Measured here, now.",
            lab::SCALING_GRID.0,
            lab::SCALING_GRID.1
        );
        let probe = &view.state.probe;
        let Some(points) = measurement(&mut self.brute, ui, ctx, view, generation, &caption, || {
            lab::scaling_factors(probe)
                .into_iter()
                .map(|f| {
                    let p = probe.clone();
                    Box::new(move || lab::measure_brute_force(&p, f)) as Step<BruteForcePoint>
                })
                .collect()
        }) else {
            return;
        };
        // The two largest S, where fixed per-call costs matter least.
        if let [.., a, b] = points.as_slice() {
            ui.label(format!(
                "From S = {} to {} (×{:.0}) the brute force took ×{:.1} the time (O(S·T) predicts ×{:.0}); at \
                 S = {}, SH is {:.0}× faster.",
                a.texels,
                b.texels,
                b.texels as f64 / a.texels as f64,
                b.brute_seconds / a.brute_seconds.max(1e-12),
                b.texels as f64 / a.texels as f64,
                b.texels,
                b.brute_seconds / b.sh_seconds.max(1e-12)
            ));
        }
        table(ui, "brute table", &["S (texels)", "S·T", "brute force", "SH (order 2)", "ratio"], |ui| {
            for p in &points {
                ui.label(p.texels.to_string());
                ui.label(format!("{:.2e}", (p.texels * p.normals) as f64));
                ui.label(ms(p.brute_seconds));
                ui.label(ms(p.sh_seconds));
                ui.label(format!("{:.0}×", p.brute_seconds / p.sh_seconds.max(1e-12)));
                ui.end_row();
            }
        });
        let line = |f: fn(&BruteForcePoint) -> f64| -> PlotPoints {
            points.iter().map(|p| [((p.texels * p.normals) as f64).log10(), (f(p) * 1e3).max(1e-6).log10()]).collect()
        };
        Plot::new("brute plot")
            .height(ui.available_height().max(160.0))
            .legend(Legend::default())
            .x_axis_label("log10 S·T")
            .y_axis_label("log10 ms")
            .show(ui, |p| {
                p.line(Line::new("brute force", line(|p| p.brute_seconds)).color(ORANGE));
                p.points(Points::new("brute force", line(|p| p.brute_seconds)).color(ORANGE).radius(3.0));
                p.line(Line::new("SH", line(|p| p.sh_seconds)).color(BLUE));
                p.points(Points::new("SH", line(|p| p.sh_seconds)).color(BLUE).radius(3.0));
            });
    }

    fn order_cost(&mut self, ui: &mut egui::Ui, ctx: &egui::Context, view: &View) {
        let state = view.state;
        let key = (view.generation, view.window_choice, state.exact.is_some());
        if state.exact.is_none() && !state.coefficients_only {
            ui.label("Computing the brute force first (the truth each order is measured against)…");
            return;
        }
        let caption = format!(
            "{} with window {}: error against the brute force, and time on this device (CPU; the brute force \
             took {} over {} texels for {} normals).",
            state.probe.name,
            view.window_choice.label(),
            ms(state.exact_seconds),
            state.exact_texels,
            lab::EXACT_GRID.0 * lab::EXACT_GRID.1
        );
        let Some(rows) = measurement(&mut self.order_cost, ui, ctx, view, key, &caption, || {
            // The state shares its probe: cloning it copies coefficients and maps.
            let shared = Arc::new(state.clone());
            let window = view.window_choice;
            (0..=MAX_ORDER)
                .map(|order| {
                    let s = shared.clone();
                    Box::new(move || lab::measure_order(&s, order, window)) as Step<OrderCost>
                })
                .collect()
        }) else {
            return;
        };
        let half = (ui.available_width() / 2.0 - 8.0).max(200.0);
        let height = 190.0;
        let log = |v: f64| v.max(1e-9).log10();
        ui.horizontal(|ui| {
            let error = |f: fn(&crate::reference::ErrorMetrics) -> f64| -> PlotPoints {
                rows.iter().filter_map(|r| r.error.as_ref().map(|e| [r.order as f64, log(100.0 * f(e))])).collect()
            };
            Plot::new("error per order")
                .width(half)
                .height(height)
                .legend(Legend::default())
                .x_axis_label("order L")
                .y_axis_label("log10 error %")
                .show(ui, |p| {
                    p.line(Line::new("nrms", error(|e| e.nrms[3])).color(ORANGE));
                    p.line(Line::new("max relative", error(|e| e.max_rel[3])).color(BLUE));
                });
            let time = |f: fn(&OrderCost) -> f64| -> PlotPoints {
                rows.iter().map(|r| [r.order as f64, log(f(r) * 1e3)]).collect()
            };
            let brute = log(state.exact_seconds * 1e3);
            Plot::new("time per order")
                .width(half)
                .height(height)
                .include_y(if state.exact.is_some() { brute + 0.3 } else { 0.0 })
                .legend(Legend::default())
                .x_axis_label("order L")
                .y_axis_label("log10 ms")
                .show(ui, |p| {
                    p.line(Line::new("projection", time(|r| r.project_seconds)).color(ORANGE));
                    let eval = |r: &OrderCost| r.eval_seconds * (lab::EVAL_GRID.0 * lab::EVAL_GRID.1) as f64;
                    p.line(Line::new("evaluate 64×32 normals", time(eval)).color(BLUE));
                    if state.exact.is_some() {
                        p.hline(HLine::new("brute force, 64×32 normals", brute).color(egui::Color32::GRAY));
                    }
                });
        });
        table(ui, "order table", &["L", "terms", "nrms", "max rel", "projection", "per normal"], |ui| {
            for r in &rows {
                ui.label(r.order.to_string());
                ui.label(sh::coefficient_count(r.order).to_string());
                error_cells(ui, r.error.as_ref());
                ui.label(ms(r.project_seconds));
                ui.label(format!("{:.0} ns", r.eval_seconds * 1e9));
                ui.end_row();
            }
        });
    }

    fn results(&mut self, ui: &mut egui::Ui, ctx: &egui::Context, view: &View) -> Option<Action> {
        let state = view.state;
        let mut action = None;
        if let Some(exact) = &state.exact {
            if self.result_images.as_ref().is_none_or(|(g, _)| *g != view.generation) {
                let exposure = view.scene.exposure;
                let (approx, _) = crate::reference::sh_error(&state.radiance, 2, &sh::Window::None, exact);
                let show = |map: &crate::reference::IrradianceMap| {
                    color_image(map.width, map.height, |k| {
                        map.values[k].map(|v| (v / std::f64::consts::PI) as f32 * exposure)
                    })
                };
                let images = [
                    ("exact", ctx.load_texture("res-exact", show(exact), LINEAR)),
                    ("approximate (order 2, 9 terms)", ctx.load_texture("res-approx", show(&approx), LINEAR)),
                ];
                self.result_images = Some((view.generation, images));
            }
            ui.horizontal(|ui| {
                for (label, tex) in self.result_images.iter().flat_map(|(_, i)| i) {
                    ui.vertical(|ui| {
                        ui.image((tex.id(), egui::vec2(256.0, 128.0)));
                        ui.label(egui::RichText::new(format!("{} — {label}", state.probe.name)).small());
                    });
                }
            });
        } else if state.coefficients_only {
            ui.label("A coefficient table has no image to compare with: open a probe for exact beside approximate.");
        } else {
            ui.label("Computing the brute force…");
        }
        ui.horizontal_wrapped(|ui| {
            ui.label("Irradiance error (nrms of the channel mean) of every probe measured so far:");
            #[cfg(not(target_arch = "wasm32"))]
            if self.bundled.is_none() && ui.button("measure every bundled probe").clicked() {
                let steps = crate::assets::BUNDLED_PROBES
                    .iter()
                    .map(|&(name, bytes)| {
                        Box::new(move || {
                            let mut s = ProbeState::new(lab::decode(name, bytes)?);
                            s.ensure_exact(&|_| {});
                            ResultRow::of(&s).ok_or_else(|| format!("{name}: no brute force"))
                        }) as Step<Result<ResultRow, String>>
                    })
                    .collect();
                self.bundled = Some(Stepped::start(ctx, steps));
            }
            #[cfg(target_arch = "wasm32")]
            ui.label("(open more probes from the page's menu to add rows)");
        });
        if let Some(job) = self.bundled.as_mut() {
            job.poll(ctx);
            for r in job.results() {
                match r {
                    Ok(row) => {
                        self.results.retain(|x| x.probe != row.probe);
                        self.results.push(row);
                    }
                    Err(e) => {
                        ui.colored_label(egui::Color32::from_rgb(255, 170, 60), e);
                    }
                }
            }
            if !job.done() {
                ui.add(egui::ProgressBar::new(job.fraction()).text("bundled probes").show_percentage());
            } else {
                self.bundled = None;
            }
        }
        self.results.sort_by(|a, b| a.probe.cmp(&b.probe));
        table(
            ui,
            "results table",
            &["probe", "order 0", "order 1", "order 2", "order 4", "brute force", "open"],
            |ui| {
                for r in &self.results {
                    ui.label(&r.probe);
                    for v in r.nrms {
                        ui.label(format!("{:.2}%", 100.0 * v));
                    }
                    ui.label(format!("{} ({} texels)", ms(r.brute_seconds), r.texels));
                    if ui.small_button("show").clicked() {
                        action = Some(Action::OpenProbe(r.probe.clone()));
                    }
                    ui.end_row();
                }
            },
        );
        ui.label(
            egui::RichText::new(
                "The paper's printed tables load as coefficient-only presets (probe controls); they have no image, \
                 so no error row.",
            )
            .small(),
        );
        action
    }
}

/// The projection figure works on the probe area-downsampled to this many
/// texels: enough to see the weights, quick to redo when l or m changes.
const PROJECTION_TEXELS: usize = 128 * 64;

const ORANGE: egui::Color32 = egui::Color32::from_rgb(240, 150, 40);
const BLUE: egui::Color32 = egui::Color32::from_rgb(60, 140, 255);
const LINEAR: egui::TextureOptions = egui::TextureOptions::LINEAR;

fn ms(seconds: f64) -> String {
    if seconds >= 1.0 {
        format!("{seconds:.2} s")
    } else if seconds >= 1e-3 {
        format!("{:.2} ms", seconds * 1e3)
    } else {
        format!("{:.1} µs", seconds * 1e6)
    }
}

/// The nrms and max relative error (channel mean) as two table cells, or
/// dashes before the brute force is known.
fn error_cells(ui: &mut egui::Ui, error: Option<&crate::reference::ErrorMetrics>) {
    match error {
        Some(e) => {
            ui.label(format!("{:.2}%", 100.0 * e.nrms[3]));
            ui.label(format!("{:.1}%", 100.0 * e.max_rel[3]));
        }
        None => {
            ui.label("—");
            ui.label("—");
        }
    }
}

fn table(ui: &mut egui::Ui, id: &str, header: &[&str], body: impl FnOnce(&mut egui::Ui)) {
    egui::Grid::new(id).striped(true).spacing([14.0, 2.0]).show(ui, |ui| {
        for h in header {
            ui.strong(*h);
        }
        ui.end_row();
        body(ui);
    });
}

/// Linear RGB (already exposed) to an sRGB egui image.
fn color_image(width: usize, height: usize, pixel: impl Fn(usize) -> [f32; 3]) -> egui::ColorImage {
    let mut rgb = Vec::with_capacity(width * height * 3);
    for k in 0..width * height {
        rgb.extend(pixel(k).map(|v| (linear_to_srgb(if v.is_finite() { v } else { 0.0 }) * 255.0 + 0.5) as u8));
    }
    egui::ColorImage::from_rgb([width, height], &rgb)
}

/// A signed value in −1..1 as orange (positive) or blue (negative).
fn signed(v: f64) -> [f32; 3] {
    let a = v.abs().min(1.0) as f32;
    if v >= 0.0 { [a, 0.55 * a, 0.12 * a] } else { [0.15 * a, 0.45 * a, a] }
}

/// Direction (probe frame) of the brightest texel.
fn brightest_direction(probe: &Probe) -> [f64; 3] {
    let g = probe.geometry;
    let mut best = (f32::MIN, [0.0, 0.0, 1.0]);
    for row in 0..g.height {
        for col in 0..g.width {
            let t = probe.texel(row, col);
            let y = 0.2126 * t[0] + 0.7152 * t[1] + 0.0722 * t[2];
            if y > best.0
                && let Some(d) = g.texel_direction(row, col)
            {
                best = (y, d);
            }
        }
    }
    best.1
}

/// Y_lm on a sphere seen from the front and 20° above (world frame, as the
/// viewport shows it), orange > 0 and blue < 0, shaded for shape.
fn sphere_image(n: usize, l: usize, m: i32) -> egui::ColorImage {
    let (sp, cp) = 20f64.to_radians().sin_cos();
    let mut values = vec![None; n * n];
    let mut max = 1e-300f64;
    for (k, v) in values.iter_mut().enumerate() {
        let x = 2.0 * ((k % n) as f64 + 0.5) / n as f64 - 1.0;
        let y = 1.0 - 2.0 * ((k / n) as f64 + 0.5) / n as f64;
        let r2 = x * x + y * y;
        if r2 < 1.0 {
            let z = (1.0 - r2).sqrt();
            // Camera pitched down by 20°: view (x, y, z) to world.
            let world = [x, y * cp + z * sp, -y * sp + z * cp];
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
                let c = signed(value / max).map(|c| (c * shade).max(0.04 * shade));
                rgba.extend(c.map(|c| (linear_to_srgb(c) * 255.0) as u8));
                rgba.push(255);
            }
            None => rgba.extend([0, 0, 0, 0]),
        }
    }
    egui::ColorImage::from_rgba_unmultiplied([n, n], &rgba)
}

/// Â_l / π for l ≤ 16, with the current window's weights.
fn lambert(ui: &mut egui::Ui, view: &View) {
    let window = view.scene.window;
    ui.label(format!(
        "Â_l = 2π (−1)^(l/2−1) / ((l+2)(l−1)) · l! / (2^l ((l/2)!)²) for even l ≥ 2; Â_0 = π, Â_1 = 2π/3, odd l > 1: 0. \
         So Â_2 = π/4 = {:.4}, Â_4 = −π/24 = {:.4}, Â_6 = π/64 = {:.4}. (The slide's (−1)^(l+1)/(l−1)! is a \
         transcription error.) The cosine lobe keeps bands 0–2 and all but removes the rest: a low-pass filter.",
        sh::clamped_cosine(2),
        sh::clamped_cosine(4),
        sh::clamped_cosine(6)
    ));
    let a: Vec<Bar> =
        (0..=16).map(|l| Bar::new(l as f64, sh::clamped_cosine(l) / std::f64::consts::PI).width(0.6)).collect();
    let w: PlotPoints = (0..=16).map(|l| [l as f64, window.weight(l)]).collect();
    Plot::new("lambert")
        .height(ui.available_height().max(200.0))
        .legend(Legend::default())
        .x_axis_label("band l")
        .show(ui, |p| {
            p.bar_chart(BarChart::new("Â_l / π", a).color(ORANGE));
            p.line(Line::new(format!("window w_l: {}", window.name()), w).color(BLUE));
        });
}

impl Figures {
    /// Orders 0, 1, 2 measured beside the paper's 25% / 8% / 1%.
    fn nine_terms(&mut self, ui: &mut egui::Ui, view: &View) -> Option<Action> {
        let state = view.state;
        let mut action = None;
        if state.exact.is_none() {
            ui.label(if state.coefficients_only {
                "A coefficient table has no image to measure against: open a probe."
            } else {
                "Computing the brute force (the correct image)…"
            });
            return None;
        }
        let key = (view.generation, state.exact.is_some());
        if self.nine.as_ref().is_none_or(|(k, _)| *k != key) {
            self.nine = Some((key, (0..=2).map(|order| state.error(order, &sh::Window::None)).collect()));
        }
        let errors = self.nine.as_ref().map(|(_, e)| e.as_slice()).unwrap_or_default();
        ui.label(format!("RMS error of the irradiance against the correct image, {}:", state.probe.name));
        table(ui, "nine table", &["order", "terms", "measured nrms", "max relative", "paper", ""], |ui| {
            for (order, paper) in [(0usize, "25%"), (1, "8%"), (2, "1%")] {
                let e = errors.get(order).cloned().flatten();
                ui.label(order.to_string());
                ui.label(sh::coefficient_count(order).to_string());
                error_cells(ui, e.as_ref());
                ui.label(paper);
                if ui.small_button(format!("show order {order}")).clicked() {
                    action = Some(Action::SetOrder(order));
                }
                ui.end_row();
            }
        });
        ui.label(
            egui::RichText::new(
                "The paper's figures are for its probes (Grace Cathedral, Eucalyptus Grove…). Probes with a small \
             bright sun do worse at low order: the energy sits in high bands.",
            )
            .small(),
        );
        action
    }

    /// Every window at the current order on the loaded probe.
    fn hard_cases(&mut self, ui: &mut egui::Ui, view: &View) -> Option<Action> {
        let mut action = None;
        ui.horizontal(|ui| {
            ui.label(format!("{} at order {}:", view.state.probe.name, view.scene.order));
            for name in [lab::SUN_PROBE_NAME, crate::assets::DEFAULT_PROBE_NAME] {
                if ui.add_enabled(view.state.probe.name != name, egui::Button::new(format!("use {name}"))).clicked() {
                    action = Some(Action::OpenProbe(name.to_string()));
                }
            }
        });
        // The auto window bisects and every row measures its error: once per
        // probe, order and exact map, not per frame.
        let key = (view.generation, view.scene.order, view.state.exact.is_some());
        if self.windows.as_ref().is_none_or(|(k, _)| *k != key) {
            self.windows = Some((key, lab::window_table(view.state, view.scene.order)));
        }
        let rows = self.windows.as_ref().map(|(_, r)| r.as_slice()).unwrap_or_default();
        table(ui, "windows table", &["window", "as used", "min E_L / (π · mean L)", "nrms", "max rel"], |ui| {
            for r in rows {
                ui.label(r.kind.label());
                ui.label(r.window.name());
                let text = format!("{:+.4}", r.relative_min);
                if r.relative_min < 0.0 {
                    ui.colored_label(egui::Color32::from_rgb(230, 60, 230), format!("{text} ringing"));
                } else {
                    ui.label(text);
                }
                error_cells(ui, r.error.as_ref());
                ui.end_row();
            }
        });
        let order = view.scene.order;
        Plot::new("window weights")
            .height(ui.available_height().max(140.0))
            .legend(Legend::default())
            .x_axis_label("band l")
            .y_axis_label("w_l")
            .show(ui, |p| {
                for r in rows {
                    let pts: PlotPoints = (0..=order.max(1)).map(|l| [l as f64, r.window.weight(l)]).collect();
                    p.line(Line::new(r.kind.label(), pts));
                }
            });
        action
    }
}

/// The irradiance matrices of the probe (E = nᵀMn), live, with copy buttons
/// for WGSL, GLSL and JSON.
pub(super) fn matrices(ui: &mut egui::Ui, state: &ProbeState, window: &sh::Window) {
    let windowed = sh::windowed(&state.radiance, 2, window);
    let Some(m) = sh::irradiance_matrices(&windowed) else { return };
    let c = sh::polynomial_constants();
    ui.label(format!(
        "E(n) = c1 L22 (x²−y²) + c3 L20 z² + c4 L00 − c5 L20 + 2c1 (L2−2 xy + L21 xz + L2−1 yz) + 2c2 (L11 x + L1−1 y + L10 z),  \
         c1..c5 = {:.6}, {:.6}, {:.6}, {:.6}, {:.6}  (z up; the slide's L_4x terms are L_1x and L_20)",
        c[0], c[1], c[2], c[3], c[4]
    ));
    ui.horizontal(|ui| {
        for (name, mat) in ["R", "G", "B"].iter().zip(&m) {
            ui.vertical(|ui| {
                ui.label(format!("M_{name}"));
                for row in mat {
                    let text = row.iter().map(|v| format!("{v:>8.4}")).collect::<Vec<_>>().join(" ");
                    ui.label(egui::RichText::new(text).monospace().small());
                }
            });
        }
    });
    ui.horizontal(|ui| {
        let header = format!("SH Lab: radiance of {}, order 2, window {}", state.probe.name, window.name());
        for (label, language) in
            [("copy WGSL", crate::export::Language::Wgsl), ("copy GLSL", crate::export::Language::Glsl)]
        {
            if ui.small_button(label).clicked() {
                ui.ctx().copy_text(crate::export::shader_constants(language, &header, "radiance", &windowed, Some(&m)));
            }
        }
        if ui.small_button("copy JSON").clicked() {
            ui.ctx().copy_text(crate::export::matrices_json(&m));
        }
    });
}
