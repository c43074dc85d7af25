//! A lesson as a student sees it, drawn offscreen: the app's own model and
//! lecture open the lesson (its scene, probe, exposure and camera), perform
//! its first N steps the way the step buttons do, wait for every
//! computation, then render the viewport (`shlab render --lesson`) or the
//! lesson's figure alone (`--figure`), for lecturers' slides and for tests.

use super::lecture::Lecture;
use eframe::egui;
use eframe::egui_wgpu;
use shlab_core::lesson::SETTLE_SECONDS;
use shlab_core::model::{Model, ProbeState};
use shlab_core::scene::Scene;
use shlab_core::sh::WindowKind;
use shlab_render::bindings::Bindings;

/// Frames a figure is drawn before it is captured: its memos fill and its
/// layout settles (egui sizes some widgets on the second pass).
const FIGURE_FRAMES: usize = 4;

/// The model and lecture after opening lesson `id` the way the app does
/// and performing its first `steps` steps (all of them when more are
/// asked), with every job they started (loading, the exact map for an
/// exact view or the figure) finished.
pub fn open_lesson(id: &str, steps: usize) -> Result<(Model, Lecture), String> {
    let mut model = fresh_model();
    let mut lecture = Lecture::new(None, &mut model);
    if !lecture.open(id, &mut model) {
        let ids: Vec<&str> = lecture.lessons().iter().map(|l| l.id.as_str()).collect();
        return Err(format!("no lesson '{id}' (the lessons: {})", ids.join(", ")));
    }
    let lesson = lecture.current().cloned().ok_or_else(|| format!("lesson '{id}' did not open"))?;
    let failed = |e: String| format!("lesson '{id}': {e}");
    model.settle(lecture.needs(), SETTLE_SECONDS).map_err(failed)?;
    for step in lesson.steps.iter().take(steps) {
        step.perform(&mut model, lecture.needs()).map_err(failed)?;
    }
    if let Some(e) = model.errors.first() {
        return Err(failed(e.clone()));
    }
    Ok((model, lecture))
}

/// The model the app starts with: the default probe on a fresh scene.
fn fresh_model() -> Model {
    let state = ProbeState::new(shlab_core::assets::default_probe());
    let scene = Scene { exposure: shlab_core::model::auto_exposure(&state.radiance), ..Scene::fresh() };
    Model::new(state, scene, WindowKind::None, std::sync::Arc::new(|| {}), Bindings::exact_effects())
}

/// Lesson `id`'s viewport after `steps` steps at `width`×`height`, RGBA8 (sRGB).
pub fn render_lesson(id: &str, steps: usize, width: u32, height: u32) -> Result<Vec<u8>, String> {
    let (model, _) = open_lesson(id, steps)?;
    let mut state = model.probe().clone();
    shlab_render::upload::render_offscreen(model.scene(), &mut state, width, height).map_err(|e| e.to_string())
}

/// Lesson `id`'s viewport as it opens and after each of its steps, in
/// order, at `width`×`height`, RGBA8 (sRGB), each with the effects it was
/// drawn with: what a student stepping through it sees at every point.
pub fn render_lesson_steps(
    id: &str,
    width: u32,
    height: u32,
) -> Result<Vec<(shlab_core::scene::Effects, Vec<u8>)>, String> {
    let (mut model, lecture) = open_lesson(id, 0)?;
    let steps = lecture.current().map(|l| l.steps.clone()).unwrap_or_default();
    let mut frames = Vec::new();
    let render = |model: &Model| {
        let mut state = model.probe().clone();
        shlab_render::upload::render_offscreen(model.scene(), &mut state, width, height)
            .map(|image| (model.scene().effects, image))
            .map_err(|e| e.to_string())
    };
    frames.push(render(&model)?);
    for (i, step) in steps.iter().enumerate() {
        step.perform(&mut model, lecture.needs()).map_err(|e| format!("lesson '{id}' step {}: {e}", i + 1))?;
        frames.push(render(&model).map_err(|e| format!("lesson '{id}' after step {}: {e}", i + 1))?);
    }
    Ok(frames)
}

/// Lesson `id`'s figure after `steps` steps, alone, drawn by egui at
/// `width`×`height` pixels in the app's style (dark; presenter type when
/// `presenter`), RGBA8 (sRGB).
pub fn render_figure(id: &str, steps: usize, width: u32, height: u32, presenter: bool) -> Result<Vec<u8>, String> {
    let (mut model, mut lecture) = open_lesson(id, steps)?;
    if !lecture.has_figure() {
        return Err(format!("lesson '{id}' has no figure"));
    }
    let ctx = egui::Context::default();
    super::style::apply(&ctx, true, presenter);
    let screen = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(width as f32, height as f32));
    let mut textures = egui::TexturesDelta::default();
    let mut output = None;
    let timer = shlab_core::platform::Timer::start();
    // Frames drawn since nothing was being computed: the figure is captured
    // once it has been drawn FIGURE_FRAMES times with every result in.
    let mut settled = 0;
    while settled < FIGURE_FRAMES {
        let input = egui::RawInput { screen_rect: Some(screen), ..Default::default() };
        let out = ctx.run_ui(input, |ui| {
            egui::CentralPanel::default().show(ui, |ui| lecture.figure_ui(ui, &model));
        });
        textures.append(out.textures_delta.clone());
        output = Some(out);
        model.advance(lecture.needs(), 1.0);
        if timer.seconds() > SETTLE_SECONDS {
            return Err(format!("lesson '{id}': its figure's computations did not finish in {SETTLE_SECONDS} s"));
        }
        if model.busy() || lecture.figure_measuring() {
            settled = 0;
            std::thread::sleep(std::time::Duration::from_millis(20));
        } else {
            settled += 1;
        }
    }
    let output = output.expect("drawn at least once");
    paint(&ctx, output.shapes, &textures, width, height).map_err(|e| format!("lesson '{id}': its figure: {e}"))
}

/// egui's shapes painted by egui-wgpu on the headless device.
fn paint(
    ctx: &egui::Context,
    shapes: Vec<egui::epaint::ClippedShape>,
    textures: &egui::TexturesDelta,
    width: u32,
    height: u32,
) -> Result<Vec<u8>, shlab_render::RenderError> {
    let (device, queue, _) = shlab_render::headless_device()?;
    let format = shlab_render::TARGET_FORMAT;
    let mut egui_renderer = egui_wgpu::Renderer::new(&device, format, egui_wgpu::RendererOptions::default());
    for (id, deltas) in &textures.set {
        for delta in deltas {
            egui_renderer.update_texture(&device, &queue, *id, delta);
        }
    }
    let screen = egui_wgpu::ScreenDescriptor { size_in_pixels: [width, height], pixels_per_point: 1.0 };
    let primitives = ctx.tessellate(shapes, 1.0);
    let mut encoder = device.create_command_encoder(&Default::default());
    let buffers = egui_renderer.update_buffers(&device, &queue, &mut encoder, &primitives, &screen);
    let texture = shlab_render::texture_2d(
        &device,
        "figure",
        width,
        height,
        format,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
    );
    let view = texture.create_view(&Default::default());
    {
        let mut pass = encoder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("figure"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                    depth_slice: None,
                })],
                ..Default::default()
            })
            .forget_lifetime();
        egui_renderer.render(&mut pass, &primitives, &screen);
    }
    queue.submit(buffers.into_iter().chain([encoder.finish()]));
    shlab_render::readback::read_texture(&device, &queue, &texture, width, height, 4)
}
