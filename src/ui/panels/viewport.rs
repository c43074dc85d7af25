//! The 3D viewport: the renderer draws the model's scene into a texture
//! egui shows; drag orbits, Shift+drag turns the probe (yaw and pitch),
//! Alt+drag rolls it, the wheel zooms, a double-click resets; the
//! surface point under the cursor feeds the equation's values; the error
//! view gets its colour legend.

use crate::model::{Model, Timer};
use crate::render::upload::Uploaded;
use crate::render::{Renderer, TARGET_FORMAT};
use crate::scene::{Camera, Effects, MeshKind};
use eframe::egui;

/// The texture the scene is drawn into, registered with egui.
struct Target {
    _texture: wgpu::Texture,
    view: wgpu::TextureView,
    id: egui::TextureId,
    size: (u32, u32),
}

/// The GPU side of the app: renderer, target, what was uploaded, picking.
pub struct Viewport {
    renderer: Option<Renderer>,
    target: Option<Target>,
    uploaded: Uploaded,
    /// Backend and adapter, as the status line shows them.
    pub adapter: String,
    /// The mesh the cursor is picked against, and the point under it.
    pick_mesh: Option<(MeshKind, crate::scene::Mesh)>,
    pub hover: Option<crate::scene::Hit>,
    /// Frames the renderer drew on this device (the recovery test reads it).
    pub frames_drawn: u64,
}

impl std::fmt::Debug for Viewport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Viewport").field("adapter", &self.adapter).finish_non_exhaustive()
    }
}

impl Viewport {
    /// On eframe's wgpu device, or without one (tests): then it says so.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Viewport {
        let (renderer, adapter) = match cc.wgpu_render_state.as_ref() {
            Some(rs) => {
                let info = rs.adapter.get_info();
                (
                    Some(Renderer::new(rs.device.clone(), rs.queue.clone())),
                    format!("{} ({:?})", info.name, info.backend),
                )
            }
            None => (None, "no wgpu device".to_string()),
        };
        Viewport {
            renderer,
            target: None,
            uploaded: Uploaded::default(),
            adapter,
            pick_mesh: None,
            hover: None,
            frames_drawn: 0,
        }
    }

    /// The key's shader size and bindings, and how many pipelines exist.
    pub fn shader_ui(&mut self, ui: &mut egui::Ui, key: Effects) {
        let Some(renderer) = self.renderer.as_mut() else { return };
        match renderer.variant(key) {
            Ok(v) => {
                let s = &v.stats;
                ui.label(
                    egui::RichText::new(format!(
                        "key {key}: {} WGSL lines, {} functions, {} naga expressions; binds {}",
                        s.wgsl_lines,
                        s.functions,
                        s.expressions,
                        v.binding_names().join(", ")
                    ))
                    .small(),
                );
            }
            Err(e) => {
                ui.colored_label(egui::Color32::RED, e.to_string());
            }
        }
        let compiled = renderer.compiled_keys().len();
        ui.label(
            egui::RichText::new(format!(
                "{compiled} pipeline(s) compiled so far; backend {}; {}; {}",
                self.adapter,
                crate::render::compute::projection_path(),
                renderer.exact_path()
            ))
            .small(),
        );
    }

    pub fn ui(&mut self, ui: &mut egui::Ui, frame: &eframe::Frame, model: &mut Model) {
        let size = ui.available_size();
        let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
        let scene = &mut model.scene;
        if response.dragged() {
            let d = response.drag_delta();
            let modifiers = ui.input(|i| i.modifiers);
            if !turn_probe_by_drag(&mut scene.probe_rotation, modifiers, d) {
                scene.camera.orbit(d.x * 0.01, d.y * 0.01);
            }
        }
        if response.double_clicked() {
            scene.camera = Camera::default();
        }
        // The surface point under the cursor, for the equation's values.
        self.hover = None;
        if scene.effects.intersects(Effects::AMBIENT | Effects::DIFFUSE | Effects::SPECULAR)
            && let Some(pos) = response.hover_pos()
        {
            let kind = scene.mesh;
            if self.pick_mesh.as_ref().is_none_or(|(k, _)| *k != kind) {
                self.pick_mesh = Some((kind, crate::scene::Mesh::build(kind)));
            }
            if let Some((_, mesh)) = &self.pick_mesh {
                let ndc = [
                    2.0 * (pos.x - rect.left()) / rect.width() - 1.0,
                    1.0 - 2.0 * (pos.y - rect.top()) / rect.height(),
                ];
                self.hover = crate::scene::pick(scene, mesh, rect.width() / rect.height().max(1.0), ndc);
            }
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                scene.camera.zoom((-scroll * 0.002).exp());
            }
        }
        let ppp = ui.pixels_per_point();
        let px = ((rect.width() * ppp).round().max(1.0) as u32, (rect.height() * ppp).round().max(1.0) as u32);
        let (Some(renderer), Some(rs)) = (self.renderer.as_mut(), frame.wgpu_render_state()) else {
            let font = egui::FontId::proportional(20.0);
            ui.painter().text(rect.center(), egui::Align2::CENTER_CENTER, "no GPU device", font, egui::Color32::RED);
            return;
        };
        // A drag may have turned the probe this frame: the coefficients follow now.
        model.refresh();
        let turned = (model.scene.probe_rotation, model.radiance().as_slice());
        self.uploaded.sync(renderer, model.scene.effects, model.probe(), model.probe_id(), turned);
        if self.target.as_ref().is_none_or(|v| v.size != px) {
            let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING;
            let texture = crate::render::texture_2d(renderer.device(), "viewport", px.0, px.1, TARGET_FORMAT, usage);
            let view = texture.create_view(&Default::default());
            let mut egui_renderer = rs.renderer.write();
            let filter = wgpu::FilterMode::Linear;
            let id = match self.target.take() {
                Some(old) => {
                    egui_renderer.update_egui_texture_from_wgpu_texture(renderer.device(), &view, filter, old.id);
                    old.id
                }
                None => egui_renderer.register_native_texture(renderer.device(), &view, filter),
            };
            self.target = Some(Target { _texture: texture, view, id, size: px });
        }
        let Some(target) = self.target.as_ref() else { return };
        let timer = Timer::start();
        match renderer.render(&model.scene, &target.view, px.0, px.1) {
            Ok(()) => self.frames_drawn += 1,
            Err(e) => model.note(format!("render: {e}")),
        }
        if renderer.watching_shaders() {
            // Debug builds: look at shaders/ again in a second (hot reload).
            ui.ctx().request_repaint_after(std::time::Duration::from_secs(1));
        }
        model.render_ms = (timer.seconds() * 1e3) as f32;
        let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        ui.painter().image(target.id, rect, uv, egui::Color32::WHITE);
        if model.scene.effects.contains(Effects::ERROR_VIEW) {
            error_legend(ui, rect, model.scene.error_range);
        }
    }
}

/// Shift+drag turns the probe (horizontal: yaw, vertical: pitch), Alt+drag
/// rolls it: the lighting turns, not the camera. Returns whether it did.
pub fn turn_probe_by_drag(
    turn: &mut crate::scene::ProbeRotation,
    modifiers: egui::Modifiers,
    drag: egui::Vec2,
) -> bool {
    if modifiers.shift {
        turn.yaw += drag.x * 0.01;
        turn.pitch += drag.y * 0.01;
    } else if modifiers.alt {
        turn.roll += drag.x * 0.01;
    } else {
        return false;
    }
    *turn = turn.wrapped();
    true
}

/// The error view's colour scale, drawn over the viewport's corner from
/// the same ramp the shader reads.
fn error_legend(ui: &egui::Ui, rect: egui::Rect, range: f32) {
    let stops = crate::render::ERROR_RAMP;
    let bar = egui::Rect::from_min_size(rect.left_bottom() + egui::vec2(12.0, -36.0), egui::vec2(200.0, 12.0));
    let painter = ui.painter();
    let segments = stops.len() - 1;
    let steps = 40;
    for i in 0..steps {
        let t = (i as f32 + 0.5) / steps as f32 * segments as f32;
        let k = (t.floor() as usize).min(segments - 1);
        let f = t - k as f32;
        let mix = |a: f32, b: f32| ((a + (b - a) * f) * 255.0).round() as u8;
        let (a, b) = (stops[k], stops[k + 1]);
        let x0 = bar.left() + bar.width() * i as f32 / steps as f32;
        let seg = egui::Rect::from_min_max(
            egui::pos2(x0, bar.top()),
            egui::pos2(x0 + bar.width() / steps as f32 + 0.5, bar.bottom()),
        );
        painter.rect_filled(seg, 0.0, egui::Color32::from_rgb(mix(a[0], b[0]), mix(a[1], b[1]), mix(a[2], b[2])));
    }
    painter.rect_stroke(bar, 0.0, egui::Stroke::new(1.0, egui::Color32::GRAY), egui::StrokeKind::Outside);
    let font = egui::FontId::proportional(12.0);
    let below = egui::vec2(0.0, 2.0);
    painter.text(bar.left_bottom() + below, egui::Align2::LEFT_TOP, "0%", font.clone(), egui::Color32::WHITE);
    let top = format!("≥ {:.0}%", range * 100.0);
    painter.text(bar.right_bottom() + below, egui::Align2::RIGHT_TOP, top, font.clone(), egui::Color32::WHITE);
    let magenta = egui::Color32::from_rgb(255, 0, 255);
    painter.text(bar.right_top() + egui::vec2(8.0, 0.0), egui::Align2::LEFT_TOP, "magenta: E_L < 0", font, magenta);
}
