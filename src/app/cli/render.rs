//! `shlab render`: the scene offscreen to a PNG (headless, lavapipe works).

use super::{CliError, ProbeArgs, WindowArgs, load, parse_layout_choice, parse_size, window_for};
use shlab_core::model::ProbeState;
use shlab_core::probe::LayoutChoice;
use shlab_core::scene::{Effects, MeshKind};
use shlab_render::Bindings;
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Render this lesson's viewport as a student sees it on opening it
    /// (its probe, effects, mesh, order, window, camera and exposure; every
    /// computation finished first). The scene options below are ignored then.
    #[arg(long)]
    lesson: Option<String>,
    /// With --lesson: perform the lesson's first N steps first, as its step
    /// buttons do (0, the default: as it opens).
    #[arg(long, default_value_t = 0, requires = "lesson")]
    step: usize,
    /// With --lesson: render the lesson's figure alone (egui, the app's
    /// style) instead of its viewport.
    #[arg(long, requires = "lesson")]
    figure: bool,
    /// With --figure: presenter mode's larger type.
    #[arg(long, requires = "figure")]
    presenter: bool,
    /// Probe file; the embedded default probe when left out.
    #[arg(long)]
    probe: Option<String>,
    #[arg(long, default_value = "auto", value_parser = parse_layout_choice)]
    layout: LayoutChoice,
    /// sphere, torus, plane, teapot or objects.
    #[arg(long, default_value = "sphere", value_parser = MeshKind::parse)]
    mesh: MeshKind,
    /// Comma-separated: ambient,diffuse,specular,blinn,sh,exact,error,reflection,bump,background,radiance,split.
    #[arg(long, default_value = "ambient,diffuse,specular", value_parser = Effects::parse)]
    effects: Effects,
    #[arg(long, default_value_t = 2)]
    order: usize,
    #[command(flatten)]
    window: WindowArgs,
    /// Image size WxH, at most 4096x4096.
    #[arg(long, default_value = "256x256", value_parser = parse_render_size)]
    size: (usize, usize),
    /// Camera yaw and pitch in degrees (yaw 0 looks along −Z).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    yaw: f32,
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pitch: f32,
    /// Linear exposure of the image-based terms (sh, exact, reflection,
    /// background; lights are never scaled); by default chosen for the
    /// picture: 0.3 / mean radiance with sh or exact, else 0.18 / the probe's
    /// log-average luminance.
    #[arg(long)]
    exposure: Option<f32>,
    #[arg(long)]
    out: String,
}

/// `--size`: WxH with both sides at most 4096.
fn parse_render_size(s: &str) -> Result<(usize, usize), String> {
    let (w, h) = parse_size(s)?;
    if w > 4096 || h > 4096 {
        return Err(format!("{s}: at most 4096×4096"));
    }
    Ok((w, h))
}

pub fn run(args: Args) -> Result<(), CliError> {
    let Args {
        lesson,
        step,
        figure,
        presenter,
        probe,
        layout,
        mesh,
        effects,
        order,
        window,
        size,
        yaw,
        pitch,
        exposure,
        out,
    } = args;
    let (w, h) = size;
    if let Some(id) = lesson {
        let start = Instant::now();
        let (w32, h32) = (w as u32, h as u32);
        let image = if figure {
            shlab::ui::headless::render_figure(&id, step, w32, h32, presenter)
        } else {
            shlab::ui::headless::render_lesson(&id, step, w32, h32)
        }
        .map_err(CliError::Lesson)?;
        image::save_buffer(&out, &image, w32, h32, image::ExtendedColorType::Rgba8)
            .map_err(|source| CliError::WriteImage { path: out.clone(), source })?;
        let what = if figure { "figure" } else { "viewport" };
        eprintln!(
            "wrote {out} (lesson {id}'s {what} after {step} step(s), {w}×{h}, {:.2} s)",
            start.elapsed().as_secs_f64()
        );
        return Ok(());
    }
    let mut scene = shlab_core::scene::Scene {
        effects,
        mesh,
        order: order.min(shlab_core::scene::MAX_ORDER),
        ..Default::default()
    };
    scene.camera.yaw = yaw.to_radians();
    scene.camera.pitch = pitch.to_radians();
    let p = match &probe {
        Some(path) => load(&ProbeArgs { probe: path.clone(), layout })?,
        None => shlab_core::assets::default_probe(),
    };
    let start = Instant::now();
    // Projected once, at the renderer's maximum order: the window, the
    // exposure and the GPU's coefficients all come from this.
    let mut state = ProbeState::new(p);
    scene.window = window_for(&window, &state.radiance, scene.order)?;
    let image_based = Bindings::of(scene.effects).reads_probe();
    scene.exposure =
        exposure.unwrap_or(if image_based { shlab_core::model::picture_exposure(scene.effects, &state) } else { 1.0 });
    let image = shlab_render::upload::render_offscreen(&scene, &mut state, w as u32, h as u32)?;
    image::save_buffer(&out, &image, w as u32, h as u32, image::ExtendedColorType::Rgba8)
        .map_err(|source| CliError::WriteImage { path: out.clone(), source })?;
    eprintln!("wrote {out} ({w}×{h}, effects {}, {:.2} s)", scene.effects, start.elapsed().as_secs_f64());
    Ok(())
}
