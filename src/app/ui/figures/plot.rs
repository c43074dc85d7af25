//! What several figures draw with: colours, tables, images of maps, time
//! formatting, and a stepped measurement with its progress bar.

use eframe::egui;
use shlab_core::model::Model;
use shlab_core::model::jobs::{Step, Stepped};
use shlab_core::probe::{Probe, linear_to_srgb};
use shlab_core::reference::{ErrorMetrics, IrradianceMap};

pub const ORANGE: egui::Color32 = egui::Color32::from_rgb(240, 150, 40);
pub const BLUE: egui::Color32 = egui::Color32::from_rgb(60, 140, 255);
pub const GREEN: egui::Color32 = egui::Color32::from_rgb(70, 180, 90);
pub const LINEAR: egui::TextureOptions = egui::TextureOptions::LINEAR;

/// Space held for a picture still being computed: a framed box of `size`
/// with `text` in its middle, so nothing moves when the picture arrives.
pub fn placeholder(ui: &mut egui::Ui, size: egui::Vec2, text: &str) -> egui::Response {
    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::hover());
    let visuals = ui.visuals();
    ui.painter().rect_filled(rect, 2.0, visuals.extreme_bg_color);
    ui.painter().rect_stroke(rect, 2.0, visuals.widgets.noninteractive.bg_stroke, egui::StrokeKind::Inside);
    let font = crate::ui::style::small_font(ui);
    let galley = ui.painter().layout(text.to_string(), font, visuals.text_color(), (rect.width() - 8.0).max(1.0));
    let at = rect.center() - galley.size() / 2.0;
    ui.painter().with_clip_rect(rect).galley(at, galley, visuals.text_color());
    response
}

/// "computing the exact irradiance: 40%" while the brute force runs.
pub fn computing_text(model: &Model) -> String {
    let fraction = model.jobs().progress().into_iter().find(|(l, _)| l.starts_with("exact")).map(|(_, f)| f);
    match fraction {
        Some(f) => format!("computing the exact irradiance: {:.0}%", 100.0 * f),
        None => "computing the exact irradiance…".to_string(),
    }
}

/// A time in s, ms or µs, whichever reads best.
pub fn ms(seconds: f64) -> String {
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
pub fn error_cells(ui: &mut egui::Ui, error: Option<&ErrorMetrics>) {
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

/// A striped grid with a bold header row, in figure text (the `Small` style).
pub fn table(ui: &mut egui::Ui, id: &str, header: &[&str], body: impl FnOnce(&mut egui::Ui)) {
    ui.style_mut().override_text_style = Some(egui::TextStyle::Small);
    egui::Grid::new(id).striped(true).spacing([10.0, 2.0]).show(ui, |ui| {
        for h in header {
            ui.strong(*h);
        }
        ui.end_row();
        body(ui);
    });
}

/// A plot legend in figure text (the `Small` style), half-transparent so
/// the curves under it stay visible.
pub fn legend() -> egui_plot::Legend {
    egui_plot::Legend::default().text_style(egui::TextStyle::Small).background_alpha(0.6)
}

/// The largest common height for images of these width÷height `aspects`,
/// laid out in order in rows of `columns` each, with `label` points of
/// text under every row, inside `available` (the figure's rect): the
/// column count that makes the images biggest, and that height. Images are
/// shown at their natural aspect, never cropped.
pub fn fit_rows(aspects: &[f32], label: f32, available: egui::Vec2, spacing: egui::Vec2) -> (usize, f32) {
    let n = aspects.len().max(1);
    let mut best = (n, 1.0_f32);
    for columns in 1..=n {
        let rows: Vec<&[f32]> = aspects.chunks(columns).collect();
        let by_width = rows
            .iter()
            .map(|r| (available.x - spacing.x * (r.len() as f32 - 1.0)) / r.iter().sum::<f32>())
            .fold(f32::INFINITY, f32::min);
        let count = rows.len() as f32;
        let by_height = (available.y - count * label - spacing.y * (2.0 * count - 1.0)) / count;
        let height = by_width.min(by_height);
        if height > best.1 {
            best = (columns, height);
        }
    }
    (best.0, best.1.max(1.0))
}

/// Linear RGB (already exposed) to an sRGB egui image.
pub fn color_image(width: usize, height: usize, pixel: impl Fn(usize) -> [f32; 3]) -> egui::ColorImage {
    let mut rgb = Vec::with_capacity(width * height * 3);
    for k in 0..width * height {
        rgb.extend(pixel(k).map(|v| (linear_to_srgb(if v.is_finite() { v } else { 0.0 }) * 255.0 + 0.5) as u8));
    }
    egui::ColorImage::from_rgb([width, height], &rgb)
}

/// A probe's pixels times `exposure`, as a texture.
pub fn probe_texture(ctx: &egui::Context, name: &str, probe: &Probe, exposure: f32) -> egui::TextureHandle {
    let image = color_image(probe.width(), probe.height(), |k| probe.pixels[k].map(|v| v * exposure));
    ctx.load_texture(name, image, LINEAR)
}

/// An irradiance map shown as E/π (the colour of a white Lambertian
/// surface) times `exposure`, as a texture.
pub fn irradiance_texture(ctx: &egui::Context, name: &str, map: &IrradianceMap, exposure: f32) -> egui::TextureHandle {
    let image =
        color_image(map.width, map.height, |k| map.values[k].map(|v| (v / std::f64::consts::PI) as f32 * exposure));
    ctx.load_texture(name, image, LINEAR)
}

/// A signed value in −1..1 as orange (positive) or blue (negative).
pub fn signed(v: f64) -> [f32; 3] {
    let a = v.abs().min(1.0) as f32;
    if v >= 0.0 { [a, 0.55 * a, 0.12 * a] } else { [0.15 * a, 0.45 * a, a] }
}

/// Direction (probe frame) of the brightest texel.
pub fn brightest_direction(probe: &Probe) -> [f64; 3] {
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

/// A stepped measurement in `slot`, (re)started when `key` changes and the
/// app is idle (timings taken while it loads or sums would measure that),
/// shown with its caption, progress and a "measure again" button. Returns
/// the results so far, or None while it waits to start.
pub fn measurement<K: PartialEq, R: Clone + Send + 'static>(
    slot: &mut Option<(K, Stepped<R>)>,
    ui: &mut egui::Ui,
    model: &Model,
    key: K,
    caption: &str,
    steps: impl FnOnce() -> Vec<Step<R>>,
) -> Option<Vec<R>> {
    if slot.as_ref().is_none_or(|(k, _)| *k != key) {
        if model.busy() {
            ui.label("Waiting for the app's own work to finish before timing anything…");
            return None;
        }
        *slot = Some((key, Stepped::start(model.jobs().waker(), steps())));
    }
    let (_, job) = slot.as_mut()?;
    job.poll();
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
