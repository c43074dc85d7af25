//! The window a student looks at: controls on the left, the live 3D
//! viewport in the middle, numbers and status at the bottom.
//!
//! Heavy work (decoding, projection, the brute force) runs on a worker
//! thread natively; the UI keeps drawing the previous probe meanwhile and
//! shows progress. A file that fails to load leaves the previous probe in
//! place and says why.

mod figures;

use crate::lab::{self, ProbeState, Timer};
use crate::reference::ErrorMetrics;
use crate::render::{Renderer, TARGET_FORMAT};
use crate::scene::{Camera, Effects, LightKind, MAX_LIGHTS, MAX_ORDER, MAX_SHININESS, MeshKind, Scene};
use crate::sh::{self, Window};
use eframe::egui;
use std::sync::Arc;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::mpsc::{Receiver, channel};

/// The window shape chosen in the UI (the cutoff follows the order).
pub use crate::sh::WindowKind as WindowChoice;

enum JobResult {
    Probe(Result<ProbeState, String>),
    /// The file dialog was closed without a choice.
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    Cancelled,
    /// The brute-force map, its time, texel count, and the probe generation it belongs to.
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    Exact(lab::ExactResult, usize),
}

struct Job {
    what: String,
    progress: Arc<AtomicU32>,
    result: Receiver<JobResult>,
}

impl Job {
    fn fraction(&self) -> f32 {
        self.progress.load(Ordering::Relaxed) as f32 / 1000.0
    }
}

/// Runs `work` off the UI thread natively (inline on wasm, for now) and
/// wakes the UI when it is done.
fn spawn(
    ctx: &egui::Context,
    what: String,
    work: impl FnOnce(&(dyn Fn(f64) + Sync)) -> JobResult + Send + 'static,
) -> Job {
    let (sender, result) = channel();
    let progress = Arc::new(AtomicU32::new(0));
    let p = progress.clone();
    let ctx = ctx.clone();
    let run = move || {
        let report = |f: f64| {
            p.store((f.clamp(0.0, 1.0) * 1000.0) as u32, Ordering::Relaxed);
        };
        let _ = sender.send(work(&report));
        ctx.request_repaint();
    };
    #[cfg(not(target_arch = "wasm32"))]
    std::thread::spawn(run);
    #[cfg(target_arch = "wasm32")]
    run();
    Job { what, progress, result }
}

/// Decodes bytes into a probe and projects it: the loading job.
fn load_job(name: String, bytes: Vec<u8>) -> impl FnOnce(&(dyn Fn(f64) + Sync)) -> JobResult + Send + 'static {
    move |progress| {
        let probe = lab::decode(&name, &bytes);
        progress(0.5);
        JobResult::Probe(probe.map(ProbeState::new))
    }
}

struct Viewport {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    id: egui::TextureId,
    size: (u32, u32),
}

/// Cached numbers that change only with probe, order, window or exact map.
#[derive(Default)]
struct Numbers {
    /// (order, window choice, probe generation) the window was resolved for:
    /// the auto window bisects, so it is not redone per frame.
    window_key: Option<(usize, WindowChoice, usize)>,
    key: Option<(usize, Window, bool, usize)>,
    error: Option<ErrorMetrics>,
    min_irradiance: [f64; 3],
}

pub struct ShLabApp {
    /// For waking the UI from outside a frame (the page's file input).
    ctx: egui::Context,
    scene: Scene,
    window_choice: WindowChoice,
    state: ProbeState,
    probe_generation: usize,
    renderer: Option<Renderer>,
    viewport: Option<Viewport>,
    jobs: Vec<Job>,
    messages: Vec<String>,
    numbers: Numbers,
    #[cfg(not(target_arch = "wasm32"))]
    open_path: String,
    frame_ms: f32,
    render_ms: f32,
    adapter: String,
    uploaded: lab::Uploaded,
    /// The brute force on the UI thread, a few rows per frame (the browser
    /// has no threads here), with its probe generation.
    #[cfg(target_arch = "wasm32")]
    /// (job, probe generation, texels summed over, started).
    stepping_exact: Option<(crate::reference::ExactIrradianceJob, usize, usize, Timer)>,
    lessons: Vec<crate::lesson::Lesson>,
    /// The lesson shown, if any (None: free exploration).
    lesson: Option<usize>,
    /// What each visited lesson was left at, restored on return.
    lesson_states: std::collections::HashMap<usize, (Scene, WindowChoice)>,
    markdown: egui_commonmark::CommonMarkCache,
    /// Presenter mode: large type, controls hidden (F toggles).
    presenter: bool,
    /// `shlab --lessons DIR`: the folder and the newest file time seen.
    #[cfg(not(target_arch = "wasm32"))]
    lessons_dir: Option<(std::path::PathBuf, Option<std::time::SystemTime>, Timer)>,
    /// The deep link last written to the browser's address bar.
    #[cfg(target_arch = "wasm32")]
    last_link: String,
    dark: bool,
    figures: figures::Figures,
    /// Turn the probe about the up axis (a lesson can ask for it).
    spin: bool,
    /// Show every control even when the lesson lists only some.
    all_controls: bool,
    /// The mesh the cursor is picked against, and the point under it.
    pick_mesh: Option<(MeshKind, crate::scene::Mesh)>,
    hover: Option<crate::scene::Hit>,
    probe_request: Option<String>,
}

impl std::fmt::Debug for ShLabApp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ShLabApp")
            .field("scene", &self.scene)
            .field("probe", &self.state.probe.name)
            .finish_non_exhaustive()
    }
}

impl ShLabApp {
    pub fn new(cc: &eframe::CreationContext<'_>, start: AppStart) -> ShLabApp {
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
        // The UI font lacks ∈, ←, → and a few more that lessons use: fall
        // back to the monospace font's glyphs for them.
        let mut fonts = egui::FontDefinitions::default();
        if let Some(family) = fonts.families.get_mut(&egui::FontFamily::Proportional) {
            family.push("Hack".to_string());
        }
        cc.egui_ctx.set_fonts(fonts);
        let state = start.probe.unwrap_or_else(|| ProbeState::new(crate::assets::default_probe()));
        let default_effects = Effects::DIFFUSE | Effects::SPECULAR | Effects::SH_IRRADIANCE | Effects::BACKGROUND;
        let mut camera = Camera::default();
        if let Some((yaw, pitch, distance)) = start.camera {
            camera.yaw = yaw.to_radians();
            camera.orbit(0.0, pitch.to_radians());
            camera.zoom(distance / camera.distance);
        }
        let scene = Scene {
            camera,
            exposure: lab::auto_exposure(&state.radiance),
            effects: start.effects.unwrap_or(default_effects),
            mesh: start.mesh.unwrap_or(MeshKind::Sphere),
            order: start.order.unwrap_or(2).min(MAX_ORDER),
            material: crate::scene::Material { ka: 0.0, ..Default::default() },
            ..Default::default()
        };
        let mut app = ShLabApp {
            ctx: cc.egui_ctx.clone(),
            scene,
            window_choice: start.window.unwrap_or(WindowChoice::None),
            state,
            probe_generation: 0,
            renderer,
            viewport: None,
            jobs: Vec::new(),
            messages: Vec::new(),
            numbers: Numbers::default(),
            #[cfg(not(target_arch = "wasm32"))]
            open_path: String::new(),
            frame_ms: 0.0,
            render_ms: 0.0,
            adapter,
            uploaded: lab::Uploaded::default(),
            #[cfg(target_arch = "wasm32")]
            stepping_exact: None,
            #[cfg(target_arch = "wasm32")]
            last_link: String::new(),
            lessons: Vec::new(),
            lesson: None,
            lesson_states: Default::default(),
            markdown: Default::default(),
            presenter: false,
            #[cfg(not(target_arch = "wasm32"))]
            lessons_dir: None,
            dark: true,
            figures: Default::default(),
            spin: false,
            all_controls: false,
            pick_mesh: None,
            hover: None,
            probe_request: None,
        };
        app.init_lessons(start.lessons_dir, start.lesson.as_deref());
        app
    }

    /// The deep link of what is shown now (see [`link_hash`]).
    pub fn link_hash(&self) -> String {
        let probe = (!self.state.coefficients_only).then_some(self.state.probe.name.as_str());
        let mut hash = link_hash(&self.scene, self.window_choice, probe);
        if let Some(l) = self.current_lesson() {
            hash = format!("lesson={}&{hash}", l.id);
        }
        hash
    }

    fn init_lessons(&mut self, dir: Option<std::path::PathBuf>, open: Option<&str>) {
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(dir) = dir {
            self.lessons_dir = Some((dir, None, Timer::start()));
            self.reload_lessons();
        }
        #[cfg(target_arch = "wasm32")]
        let _ = dir;
        if self.lessons.is_empty() {
            match crate::lesson::embedded() {
                Ok(l) => self.lessons = l,
                Err(errors) => self.messages.extend(errors.iter().map(|e| e.to_string())),
            }
        }
        if let Some(id) = open {
            match self.lessons.iter().position(|l| l.id == id) {
                Some(i) => self.go_to_lesson(i),
                None => self.messages.push(format!("no lesson '{id}' (ignored)")),
            }
        }
    }

    /// `--lessons DIR`: reads the folder when a file in it changed; a broken
    /// file leaves the previous lessons and says where it is broken.
    #[cfg(not(target_arch = "wasm32"))]
    fn reload_lessons(&mut self) {
        let Some((dir, seen, timer)) = self.lessons_dir.as_mut() else { return };
        *timer = Timer::start();
        let newest = std::fs::read_dir(&*dir)
            .ok()
            .into_iter()
            .flatten()
            .flatten()
            .filter_map(|e| e.metadata().ok()?.modified().ok())
            .max();
        if newest == *seen {
            return;
        }
        *seen = newest;
        match crate::lesson::load_dir(dir) {
            Ok(lessons) => {
                let current = self.current_lesson().map(|l| l.id.clone());
                self.lessons = lessons;
                self.lesson = current.and_then(|id| self.lessons.iter().position(|l| l.id == id));
                self.lesson_states.clear();
            }
            Err(errors) => {
                self.messages.extend(errors.iter().map(|e| format!("{e} (kept the previous lessons)")));
            }
        }
    }

    /// Shows lesson `i`: restores where it was left, or sets up its scene.
    fn go_to_lesson(&mut self, i: usize) {
        let Some(lesson) = self.lessons.get(i).cloned() else { return };
        if let Some(current) = self.lesson {
            self.lesson_states.insert(current, (self.scene.clone(), self.window_choice));
        }
        self.lesson = Some(i);
        if let Some((scene, window)) = self.lesson_states.get(&i) {
            self.scene = scene.clone();
            self.window_choice = *window;
        } else {
            self.window_choice = lesson.apply(&mut self.scene);
        }
        self.spin = lesson.scene.spin;
        if let Some(probe) = &lesson.scene.probe {
            self.open_named_probe(probe);
        }
    }

    /// Opens a bundled probe or paper preset by name, unless it is shown.
    fn open_named_probe(&mut self, name: &str) {
        if self.state.probe.name == name || self.jobs.iter().any(|j| j.what.ends_with(name)) {
            return;
        }
        if let Some((n, c)) = crate::assets::PAPER_PRESETS.iter().find(|(n, _)| *n == name) {
            self.set_state(ProbeState::from_coefficients(n, c));
            return;
        }
        #[cfg(not(target_arch = "wasm32"))]
        if let Some((n, bytes)) = crate::assets::BUNDLED_PROBES.iter().find(|(n, _)| *n == name) {
            let ctx = self.ctx.clone();
            self.load_bytes(&ctx, n.to_string(), bytes.to_vec());
            return;
        }
        if name == lab::SUN_PROBE_NAME {
            self.set_state(ProbeState::new(lab::sun_probe()));
        } else if name == crate::assets::DEFAULT_PROBE_NAME {
            self.set_state(ProbeState::new(crate::assets::default_probe()));
        } else if cfg!(target_arch = "wasm32") && crate::assets::BUNDLED_PROBE_NAMES.contains(&name) {
            // The page fetches it from probes/ (see `take_probe_request`).
            self.probe_request = Some(name.to_string());
        } else {
            self.messages.push(format!("{name} is not a bundled probe: open the file again"));
        }
    }

    /// A bundled probe the app wants and the page should fetch (the browser
    /// embeds only the default one), taken once.
    pub fn take_probe_request(&mut self) -> Option<String> {
        self.probe_request.take()
    }

    /// Presenter mode: large type, controls hidden.
    fn set_presenter(&mut self, ctx: &egui::Context, on: bool) {
        self.presenter = on;
        ctx.set_zoom_factor(if on { 1.6 } else { 1.0 });
    }

    fn lesson_keys(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() || self.lessons.is_empty() {
            return;
        }
        let (next, previous, presenter, escape) = ctx.input(|i| {
            (
                i.key_pressed(egui::Key::ArrowRight) || i.key_pressed(egui::Key::PageDown),
                i.key_pressed(egui::Key::ArrowLeft) || i.key_pressed(egui::Key::PageUp),
                i.key_pressed(egui::Key::F),
                i.key_pressed(egui::Key::Escape),
            )
        });
        let n = self.lessons.len();
        if next {
            self.go_to_lesson(self.lesson.map_or(0, |i| (i + 1).min(n - 1)));
        }
        if previous {
            self.go_to_lesson(self.lesson.map_or(0, |i| i.saturating_sub(1)));
        }
        if presenter || (escape && self.presenter) {
            self.set_presenter(ctx, !self.presenter && !escape);
        }
    }

    fn lesson_ui(&mut self, ui: &mut egui::Ui) {
        let n = self.lessons.len();
        ui.horizontal(|ui| {
            let at = self.lesson;
            if ui.add_enabled(at.is_some_and(|i| i > 0), egui::Button::new("< prev")).clicked() {
                self.go_to_lesson(at.map_or(0, |i| i - 1));
            }
            ui.label(match at {
                Some(i) => format!("lesson {} of {n}", i + 1),
                None => format!("{n} lessons"),
            });
            if ui.add_enabled(at.is_none_or(|i| i + 1 < n), egui::Button::new("next >")).clicked() {
                self.go_to_lesson(at.map_or(0, |i| i + 1));
            }
            if ui.selectable_label(self.presenter, "presenter (F)").clicked() {
                self.set_presenter(ui.ctx(), !self.presenter);
            }
        });
        egui::ComboBox::from_id_salt("lesson list")
            .selected_text(self.current_lesson().map_or("choose a lesson", |l| l.title.as_str()))
            .show_ui(ui, |ui| {
                let mut pick = None;
                for (i, l) in self.lessons.iter().enumerate() {
                    if ui.selectable_label(self.lesson == Some(i), format!("{}. {}", i + 1, l.title)).clicked() {
                        pick = Some(i);
                    }
                }
                if let Some(i) = pick {
                    self.go_to_lesson(i);
                }
            });
        ui.separator();
        let Some(lesson) = self.current_lesson().cloned() else {
            ui.label(
                "Step through the lecture with the Left and Right arrow keys (or PgUp/PgDn); F for presenter mode.",
            );
            return;
        };
        ui.heading(&lesson.title);
        ui.label(egui::RichText::new(format!("slide: {}", lesson.slide)).italics().small());
        egui::ScrollArea::vertical().show(ui, |ui| {
            egui_commonmark::CommonMarkViewer::new().show(ui, &mut self.markdown, &lesson.text);
            if !lesson.try_this.is_empty() {
                ui.add_space(8.0);
                ui.strong("Try this");
                for t in &lesson.try_this {
                    ui.label(format!("• {t}"));
                }
            }
        });
    }

    /// The backend and adapter in use, as shown in the status line.
    pub fn adapter_name(&self) -> &str {
        &self.adapter
    }

    fn load_bytes(&mut self, ctx: &egui::Context, name: String, bytes: Vec<u8>) {
        self.jobs.push(spawn(ctx, format!("loading {name}"), load_job(name, bytes)));
    }

    /// Loads a probe from bytes the page hands over (file input, drop,
    /// fetch): the browser's way in.
    pub fn open_probe_bytes(&mut self, name: String, bytes: Vec<u8>) {
        let ctx = self.ctx.clone();
        self.load_bytes(&ctx, name, bytes);
        ctx.request_repaint();
    }

    fn lessons_dir_polling(&self) -> bool {
        #[cfg(not(target_arch = "wasm32"))]
        {
            self.lessons_dir.is_some()
        }
        #[cfg(target_arch = "wasm32")]
        {
            false
        }
    }

    /// A probe decoded and projected elsewhere (the browser's worker), or
    /// why it failed: the previous probe stays then.
    pub fn open_state(&mut self, state: Result<ProbeState, String>) {
        match state {
            Ok(s) => self.set_state(s),
            Err(message) => self.messages.push(format!("{message} (kept the previous probe)")),
        }
        self.ctx.request_repaint();
    }

    /// The lesson shown, if any.
    fn current_lesson(&self) -> Option<&crate::lesson::Lesson> {
        self.lesson.and_then(|i| self.lessons.get(i))
    }

    /// Id of the lesson shown, if any.
    pub fn lesson_id(&self) -> Option<&str> {
        self.current_lesson().map(|l| l.id.as_str())
    }

    /// Ids of the lessons, in order.
    pub fn lesson_ids(&self) -> Vec<String> {
        self.lessons.iter().map(|l| l.id.clone()).collect()
    }

    /// Name of the probe shown now.
    pub fn probe_name(&self) -> &str {
        &self.state.probe.name
    }

    /// Messages shown to the user (errors and warnings), oldest first.
    pub fn messages(&self) -> &[String] {
        &self.messages
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn load_path(&mut self, ctx: &egui::Context, path: &std::path::Path) {
        let name = path.display().to_string();
        match std::fs::read(path) {
            Ok(bytes) => self.load_bytes(ctx, name, bytes),
            Err(e) => self.messages.push(format!("{name}: cannot read: {e}")),
        }
    }

    fn set_state(&mut self, state: ProbeState) {
        for w in state.probe.report.warnings(&state.probe.name) {
            self.messages.push(w);
        }
        self.scene.exposure = lab::auto_exposure(&state.radiance);
        self.state = state;
        self.probe_generation += 1;
        self.numbers = Numbers::default();
        if self.state.coefficients_only {
            self.scene.effects.set(Effects::EXACT_IRRADIANCE | Effects::ERROR_VIEW, false);
        }
    }

    fn poll_jobs(&mut self) {
        let mut finished = Vec::new();
        for (i, job) in self.jobs.iter().enumerate() {
            if let Ok(result) = job.result.try_recv() {
                finished.push((i, result));
            }
        }
        for (i, result) in finished.into_iter().rev() {
            self.jobs.remove(i);
            match result {
                JobResult::Probe(state) => self.open_state(state),
                JobResult::Cancelled => {}
                // A map for a probe replaced meanwhile is dropped.
                JobResult::Exact(result, generation) if generation == self.probe_generation => {
                    self.state.set_exact(result);
                    self.numbers = Numbers::default();
                }
                JobResult::Exact(..) => {}
            }
        }
    }

    /// Starts the brute force when a view needs it and it is not there:
    /// on a worker thread natively, a few rows per frame in the browser.
    fn ensure_exact(&mut self, ctx: &egui::Context) {
        let figure = self.figure().is_some_and(figures::needs_exact);
        let needed = (self.scene.effects.intersects(Effects::EXACT_MAP) || figure) && !self.state.coefficients_only;
        if !needed || self.state.exact.is_some() {
            return;
        }
        let generation = self.probe_generation;
        #[cfg(not(target_arch = "wasm32"))]
        {
            if self.jobs.iter().any(|j| j.what.starts_with("exact")) {
                return;
            }
            let small = self.state.small.clone();
            self.jobs.push(spawn(ctx, "exact irradiance (brute force)".into(), move |progress| {
                JobResult::Exact(lab::compute_exact(&small, progress), generation)
            }));
        }
        #[cfg(target_arch = "wasm32")]
        {
            if self.stepping_exact.as_ref().is_some_and(|(_, g, _, _)| *g == generation) {
                return;
            }
            let small = &self.state.small;
            let job = crate::reference::ExactIrradianceJob::new(small, lab::EXACT_GRID.0, lab::EXACT_GRID.1);
            self.stepping_exact = Some((job, generation, small.width() * small.height(), Timer::start()));
            ctx.request_repaint();
        }
    }

    /// Advances the in-frame brute force by about 8 ms of rows.
    #[cfg(target_arch = "wasm32")]
    fn step_exact(&mut self, ctx: &egui::Context) {
        let Some((job, generation, _, started)) = self.stepping_exact.as_mut() else { return };
        if *generation != self.probe_generation {
            self.stepping_exact = None;
            return;
        }
        let budget = Timer::start();
        while !job.done() && budget.seconds() < 0.008 {
            job.step(1);
        }
        if job.done() {
            let seconds = started.seconds();
            if let Some((job, _, texels, _)) = self.stepping_exact.take() {
                self.state.set_exact(lab::ExactResult { map: job.finish(), seconds, texels });
                self.numbers = Numbers::default();
            }
        } else {
            ctx.request_repaint();
        }
    }

    fn update_numbers(&mut self) {
        let window_key = (self.scene.order, self.window_choice, self.probe_generation);
        if self.numbers.window_key != Some(window_key) {
            self.scene.window = self.window_choice.resolve(&self.state.radiance, self.scene.order, None);
            self.numbers.window_key = Some(window_key);
        }
        let window = self.scene.window;
        let key = (self.scene.order, window, self.state.exact.is_some(), self.probe_generation);
        if self.numbers.key == Some(key) {
            return;
        }
        self.numbers.error = self.state.error(self.scene.order, &window);
        self.numbers.min_irradiance = sh::min_irradiance(&self.state.radiance, self.scene.order, &window);
        self.numbers.key = Some(key);
    }

    #[cfg_attr(target_arch = "wasm32", allow(unused_variables))]
    fn controls_ui(&mut self, ui: &mut egui::Ui, ctx: &egui::Context) {
        ui.heading("SH Lab");
        ui.horizontal(|ui| {
            if ui.selectable_label(self.dark, "dark").clicked() {
                self.dark = true;
            }
            if ui.selectable_label(!self.dark, "light").clicked() {
                self.dark = false;
            }
            // Larger type for a projector.
            let mut zoom = ctx.zoom_factor();
            if ui.add(egui::Slider::new(&mut zoom, 0.75..=2.5).text("text size")).changed() {
                ctx.set_zoom_factor(zoom);
            }
        });
        ui.separator();
        if !self.all_controls && self.lesson_limits_controls() {
            ui.checkbox(&mut self.all_controls, "show every control (this lesson shows a few)");
        }
        if self.shows("probe") {
            ui.strong("Probe");
            ui.label(format!(
                "{} — {} {}×{}{}",
                self.state.probe.name,
                self.state.probe.layout().name(),
                self.state.probe.width(),
                self.state.probe.height(),
                if self.state.coefficients_only { " (9 coefficients, no image: no exact view)" } else { "" }
            ));
            #[cfg(not(target_arch = "wasm32"))]
            ui.horizontal_wrapped(|ui| {
                for (name, bytes) in crate::assets::BUNDLED_PROBES {
                    if ui.small_button(name.trim_end_matches(".exr")).clicked() {
                        self.load_bytes(ctx, name.to_string(), bytes.to_vec());
                    }
                }
            });
            ui.horizontal_wrapped(|ui| {
                for (name, coefficients) in crate::assets::PAPER_PRESETS {
                    if ui.small_button(name).clicked() {
                        self.set_state(ProbeState::from_coefficients(name, &coefficients));
                    }
                }
            });
            #[cfg(not(target_arch = "wasm32"))]
            {
                if ui.button("Open probe…").clicked() {
                    // The dialog blocks, so it runs on the worker with the decoding.
                    self.jobs.push(spawn(ctx, "choosing a probe".into(), |progress| {
                        let picked = rfd::FileDialog::new()
                            .add_filter("light probes", &["exr", "hdr", "png", "jpg", "jpeg"])
                            .pick_file();
                        match picked {
                            None => JobResult::Cancelled,
                            Some(path) => match std::fs::read(&path) {
                                Ok(bytes) => load_job(path.display().to_string(), bytes)(progress),
                                Err(e) => JobResult::Probe(Err(format!("{}: cannot read: {e}", path.display()))),
                            },
                        }
                    }));
                }
                ui.horizontal(|ui| {
                    ui.add(
                        egui::TextEdit::singleline(&mut self.open_path)
                            .hint_text("or type a path")
                            .desired_width(150.0),
                    );
                    if ui.button("Load").clicked() && !self.open_path.trim().is_empty() {
                        let path = std::path::PathBuf::from(self.open_path.trim());
                        self.load_path(ctx, &path);
                    }
                });
            }
            ui.label(egui::RichText::new("or drop a .exr/.hdr/.png/.jpg onto the window").small());
            ui.separator();
        }

        if self.shows("mesh") {
            ui.strong("Scene");
            egui::ComboBox::from_label("mesh").selected_text(self.scene.mesh.name()).show_ui(ui, |ui| {
                for m in MeshKind::ALL {
                    ui.selectable_value(&mut self.scene.mesh, m, m.name());
                }
            });
        }
        if self.shows("effects") {
            ui.strong("Effects");
            let mut effects = self.scene.effects;
            for (e, name) in Effects::ALL {
                let mut on = effects.contains(*e);
                let enabled = !(self.state.coefficients_only && Effects::EXACT_MAP.contains(*e));
                if ui.add_enabled(enabled, egui::Checkbox::new(&mut on, *name)).changed() {
                    effects.set(*e, on);
                }
            }
            self.scene.effects = effects;
            ui.separator();
        }

        if self.shows("sh") {
            ui.strong("Spherical harmonics");
            ui.add(egui::Slider::new(&mut self.scene.order, 0..=MAX_ORDER).text("order L"));
            egui::ComboBox::from_label("window").selected_text(self.window_choice.label()).show_ui(ui, |ui| {
                for (w, _, label) in WindowChoice::ALL {
                    ui.selectable_value(&mut self.window_choice, w, label);
                }
            });
            ui.add(egui::Slider::new(&mut self.scene.exposure, 0.001..=100.0).logarithmic(true).text("exposure"));
            ui.add(
                egui::Slider::new(&mut self.scene.environment_rotation, -std::f32::consts::PI..=std::f32::consts::PI)
                    .text("probe rotation"),
            );
            ui.checkbox(&mut self.spin, "turn the probe");
            ui.add(
                egui::Slider::new(&mut self.scene.error_range, 0.01..=2.0).logarithmic(true).text("error scale top"),
            );
            ui.separator();
        }

        if self.shows("material") {
            ui.strong("Material");
            let m = &mut self.scene.material;
            ui.add(egui::Slider::new(&mut m.ka, 0.0..=1.0).text("k_a"));
            ui.add(egui::Slider::new(&mut m.kd, 0.0..=1.0).text("k_d"));
            ui.add(egui::Slider::new(&mut m.ks, 0.0..=1.0).text("k_s"));
            ui.add(egui::Slider::new(&mut m.shininess, 1.0..=MAX_SHININESS).logarithmic(true).text("m"));
            ui.add(egui::Slider::new(&mut self.scene.bump_strength, 0.0..=2.0).text("bump strength"));
            ui.separator();
        }

        if !self.shows("lights") {
            return;
        }
        ui.strong("Lights");
        let mut remove = None;
        for (i, light) in self.scene.lights.iter_mut().enumerate() {
            ui.push_id(i, |ui| {
                ui.horizontal(|ui| {
                    ui.checkbox(&mut light.enabled, format!("light {}", i + 1));
                    ui.selectable_value(&mut light.kind, LightKind::Point, "point");
                    ui.selectable_value(&mut light.kind, LightKind::Directional, "directional");
                    if ui.small_button("remove").clicked() {
                        remove = Some(i);
                    }
                });
                ui.horizontal(|ui| {
                    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                        ui.add(egui::DragValue::new(&mut light.position[k]).speed(0.05).prefix(format!("{axis} ")));
                    }
                });
                ui.horizontal(|ui| {
                    ui.color_edit_button_rgb(&mut light.color);
                    ui.add(egui::Slider::new(&mut light.intensity, 0.0..=10.0).text("I"));
                });
                if light.kind == LightKind::Point {
                    ui.horizontal(|ui| {
                        ui.label("f_att = 1/(a+bd+cd²)");
                        for (k, name) in ["a", "b", "c"].iter().enumerate() {
                            ui.add(
                                egui::DragValue::new(&mut light.attenuation[k])
                                    .speed(0.01)
                                    .range(0.0..=10.0)
                                    .prefix(format!("{name} ")),
                            );
                        }
                    });
                }
            });
        }
        if let Some(i) = remove {
            self.scene.lights.remove(i);
        }
        if self.scene.lights.len() < MAX_LIGHTS && ui.button("add light").clicked() {
            self.scene.lights.push(crate::scene::Light::point([-2.0, 1.0, 2.0], 0.8));
        }
    }

    fn equation_ui(&self, ui: &mut egui::Ui) {
        let e = self.scene.effects;
        let m = &self.scene.material;
        let mut terms = Vec::new();
        if e.contains(Effects::AMBIENT) {
            terms.push(format!("I_a·{:.2}", m.ka));
        }
        let spec = if e.contains(Effects::BLINN) { "(N·H)" } else { "(R·V)" };
        match (e.contains(Effects::DIFFUSE), e.contains(Effects::SPECULAR)) {
            (true, true) => {
                terms.push(format!("Σ f_att I_i [{:.2}(N·L) + {:.2}{spec}^{:.0}]", m.kd, m.ks, m.shininess))
            }
            (true, false) => terms.push(format!("Σ f_att I_i {:.2}(N·L)", m.kd)),
            (false, true) => terms.push(format!("Σ f_att I_i {:.2}{spec}^{:.0}", m.ks, m.shininess)),
            _ => {}
        }
        if e.contains(Effects::SH_IRRADIANCE) {
            terms.push(format!("{:.2}·E_{}(N)/π", m.kd, self.scene.order));
        }
        if e.contains(Effects::EXACT_IRRADIANCE) {
            terms.push(format!("{:.2}·E(N)/π", m.kd));
        }
        if e.contains(Effects::REFLECTION) {
            terms.push(format!("{:.2}·L(R)", m.ks));
        }
        let text = if e.contains(Effects::ERROR_VIEW) {
            "colour = |E_L − E| / E (magenta: E_L < 0)".to_string()
        } else if terms.is_empty() {
            "I = 0 (no term on)".to_string()
        } else {
            format!("I = {}", terms.join(" + "))
        };
        ui.label(egui::RichText::new(text).monospace());
        let Some(hit) = self.hover.filter(|_| !e.contains(Effects::ERROR_VIEW)) else { return };
        // The value of every term at the pixel under the cursor.
        let terms = crate::scene::terms_at(&self.scene, &hit);
        let rgb = |c: [f32; 3]| format!("({:.3}, {:.3}, {:.3})", c[0], c[1], c[2]);
        let mut parts =
            vec![format!("at the cursor: N = ({:.2}, {:.2}, {:.2})", hit.normal[0], hit.normal[1], hit.normal[2])];
        if e.contains(Effects::AMBIENT) {
            parts.push(format!("I_a k_a = {}", rgb(terms.ambient)));
        }
        for (i, l) in terms.lights.iter().enumerate() {
            parts.push(format!(
                "light {}: f_att {:.3}, N·L {:.3}, {spec} {:.3} → diffuse {}, specular {}",
                i + 1,
                l.f_att,
                l.n_dot_l,
                l.cosine,
                rgb(l.diffuse),
                rgb(l.specular)
            ));
        }
        parts.push(format!("sum of these terms = {}", rgb(terms.total())));
        for p in parts {
            ui.label(egui::RichText::new(p).monospace().small());
        }
    }

    fn numbers_ui(&self, ui: &mut egui::Ui) {
        let order = self.scene.order;
        ui.horizontal_wrapped(|ui| {
            ui.label(format!(
                "order {order} · {} coefficients · window {}",
                sh::coefficient_count(order),
                self.scene.window.name()
            ));
            ui.separator();
            match &self.numbers.error {
                Some(m) => {
                    ui.label(format!("nrms {:.2}% · max rel {:.1}%", m.nrms[3] * 100.0, m.max_rel[3] * 100.0));
                }
                None if self.state.coefficients_only => {
                    ui.label("error: no exact view for a coefficient-only preset");
                }
                None => {
                    ui.label("error: turn on 'exact' or 'error' to compute the truth");
                }
            }
            ui.separator();
            let min = self.numbers.min_irradiance.iter().fold(f64::INFINITY, |a, &b| a.min(b));
            let text = format!("min E_L {min:.3e}");
            // Ringing matters where SH irradiance is on screen.
            if min < 0.0 && self.scene.effects.intersects(Effects::SH_IRRADIANCE | Effects::ERROR_VIEW) {
                ui.colored_label(egui::Color32::from_rgb(230, 60, 230), format!("{text} (ringing)"));
            } else {
                ui.label(text);
            }
            ui.separator();
            ui.label(format!("projection (L = {MAX_ORDER}) {:.1} ms", self.state.project_seconds * 1e3));
            if self.state.exact.is_some() {
                ui.label(format!(
                    "· brute force {:.2} s over {} texels",
                    self.state.exact_seconds, self.state.exact_texels
                ));
            }
            ui.separator();
            ui.label(format!("frame {:.1} ms · render {:.1} ms", self.frame_ms, self.render_ms));
        });
    }

    /// The live irradiance matrices, folded away below the viewport.
    fn matrices_ui(&self, ui: &mut egui::Ui) {
        egui::CollapsingHeader::new("irradiance matrices M (E(n) = n^T M n, n = (x, y, z, 1))")
            .show(ui, |ui| figures::matrices(ui, &self.state, &self.scene.window));
    }

    /// The figure of the lesson shown, if it has one.
    fn figure(&self) -> Option<&str> {
        self.current_lesson().and_then(|l| l.figure.as_deref())
    }

    /// Whether a control section shows: every one outside a lesson, the
    /// lesson's own list (or all, when it lists none) inside one.
    fn shows(&self, section: &str) -> bool {
        self.all_controls
            || self.current_lesson().is_none_or(|l| l.controls.is_empty() || l.controls.iter().any(|c| c == section))
    }

    fn stepping_exact_active(&self) -> bool {
        #[cfg(target_arch = "wasm32")]
        {
            self.stepping_exact.is_some()
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            false
        }
    }

    fn lesson_limits_controls(&self) -> bool {
        self.current_lesson().is_some_and(|l| !l.controls.is_empty())
    }

    fn figure_ui(&mut self, ui: &mut egui::Ui) {
        let Some(name) = self.figure().map(str::to_string) else { return };
        let view = figures::View {
            state: &self.state,
            generation: self.probe_generation,
            scene: &self.scene,
            window_choice: self.window_choice,
            busy: !self.jobs.is_empty() || self.stepping_exact_active(),
        };
        match self.figures.show(ui, &name, &view) {
            Some(figures::Action::SetOrder(order)) => self.scene.order = order.min(MAX_ORDER),
            Some(figures::Action::OpenProbe(probe)) => self.open_named_probe(&probe),
            None => {}
        }
    }

    fn shader_ui(&mut self, ui: &mut egui::Ui) {
        let key = self.scene.effects;
        let Some(renderer) = self.renderer.as_mut() else { return };
        match renderer.variant(key) {
            Ok(v) => {
                ui.label(
                    egui::RichText::new(format!(
                        "key {key}: {} WGSL lines, {} functions, {} naga expressions; binds {}",
                        v.stats.wgsl_lines,
                        v.stats.functions,
                        v.stats.expressions,
                        v.binding_names().join(", ")
                    ))
                    .small(),
                );
            }
            Err(e) => {
                ui.colored_label(egui::Color32::RED, e);
            }
        }
        ui.label(
            egui::RichText::new(format!(
                "{} pipeline(s) compiled so far; backend {}",
                renderer.compiled_keys().len(),
                self.adapter
            ))
            .small(),
        );
    }

    fn viewport_ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let size = ui.available_size();
        let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
        if response.dragged() {
            let d = response.drag_delta();
            self.scene.camera.orbit(d.x * 0.01, d.y * 0.01);
        }
        if response.double_clicked() {
            self.scene.camera = Camera::default();
        }
        // The surface point under the cursor, for the equation's values.
        self.hover = None;
        if self.scene.effects.intersects(Effects::AMBIENT | Effects::DIFFUSE | Effects::SPECULAR)
            && let Some(pos) = response.hover_pos()
        {
            let kind = self.scene.mesh;
            if self.pick_mesh.as_ref().is_none_or(|(k, _)| *k != kind) {
                self.pick_mesh = Some((kind, crate::scene::Mesh::build(kind)));
            }
            if let Some((_, mesh)) = &self.pick_mesh {
                let ndc = [
                    2.0 * (pos.x - rect.left()) / rect.width() - 1.0,
                    1.0 - 2.0 * (pos.y - rect.top()) / rect.height(),
                ];
                self.hover = crate::scene::pick(&self.scene, mesh, rect.width() / rect.height().max(1.0), ndc);
            }
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.scene.camera.zoom((-scroll * 0.002).exp());
            }
        }
        let ppp = ui.pixels_per_point();
        let px = ((rect.width() * ppp).round().max(1.0) as u32, (rect.height() * ppp).round().max(1.0) as u32);
        let (Some(renderer), Some(rs)) = (self.renderer.as_mut(), frame.wgpu_render_state()) else {
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "no GPU device",
                egui::FontId::proportional(20.0),
                egui::Color32::RED,
            );
            return;
        };
        self.uploaded.sync(renderer, self.scene.effects, &self.state, self.probe_generation);
        if self.viewport.as_ref().is_none_or(|v| v.size != px) {
            let texture = crate::render::texture_2d(
                renderer.device(),
                "viewport",
                px.0,
                px.1,
                TARGET_FORMAT,
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            );
            let view = texture.create_view(&Default::default());
            let mut egui_renderer = rs.renderer.write();
            let id = match self.viewport.take() {
                Some(old) => {
                    egui_renderer.update_egui_texture_from_wgpu_texture(
                        renderer.device(),
                        &view,
                        wgpu::FilterMode::Linear,
                        old.id,
                    );
                    old.id
                }
                None => egui_renderer.register_native_texture(renderer.device(), &view, wgpu::FilterMode::Linear),
            };
            self.viewport = Some(Viewport { texture, view, id, size: px });
        }
        let Some(viewport) = self.viewport.as_ref() else { return };
        let timer = Timer::start();
        if let Err(e) = renderer.render(&self.scene, &viewport.view, px.0, px.1) {
            self.messages.push(format!("render: {e}"));
        }
        let _ = &viewport.texture;
        self.render_ms = (timer.seconds() * 1e3) as f32;
        ui.painter().image(
            viewport.id,
            rect,
            egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
            egui::Color32::WHITE,
        );
        if self.scene.effects.contains(Effects::ERROR_VIEW) {
            error_legend(ui, rect, self.scene.error_range);
        }
    }
}

/// The error view's colour scale, drawn over the viewport's corner.
fn error_legend(ui: &egui::Ui, rect: egui::Rect, range: f32) {
    let stops = [(0, 0, 0), (26, 51, 230), (26, 204, 77), (242, 230, 26), (230, 26, 13)];
    let bar = egui::Rect::from_min_size(rect.left_bottom() + egui::vec2(12.0, -36.0), egui::vec2(200.0, 12.0));
    let painter = ui.painter();
    // The shader's ramp, sampled in 40 steps.
    let steps = 40;
    for i in 0..steps {
        let t = (i as f32 + 0.5) / steps as f32 * 4.0;
        let k = (t.floor() as usize).min(3);
        let f = t - k as f32;
        let mix = |a: u8, b: u8| (a as f32 + (b as f32 - a as f32) * f) as u8;
        let (a, b) = (stops[k], stops[k + 1]);
        let x0 = bar.left() + bar.width() * i as f32 / steps as f32;
        let seg = egui::Rect::from_min_max(
            egui::pos2(x0, bar.top()),
            egui::pos2(x0 + bar.width() / steps as f32 + 0.5, bar.bottom()),
        );
        painter.rect_filled(seg, 0.0, egui::Color32::from_rgb(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2)));
    }
    painter.rect_stroke(bar, 0.0, egui::Stroke::new(1.0, egui::Color32::GRAY), egui::StrokeKind::Outside);
    let font = egui::FontId::proportional(12.0);
    painter.text(
        bar.left_bottom() + egui::vec2(0.0, 2.0),
        egui::Align2::LEFT_TOP,
        "0%",
        font.clone(),
        egui::Color32::WHITE,
    );
    painter.text(
        bar.right_bottom() + egui::vec2(0.0, 2.0),
        egui::Align2::RIGHT_TOP,
        format!("≥ {:.0}%", range * 100.0),
        font.clone(),
        egui::Color32::WHITE,
    );
    painter.text(
        bar.right_top() + egui::vec2(8.0, 0.0),
        egui::Align2::LEFT_TOP,
        "magenta: E_L < 0",
        font,
        egui::Color32::from_rgb(255, 0, 255),
    );
}

impl eframe::App for ShLabApp {
    /// Lets web.rs reach the app through eframe's WebRunner.
    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(self)
    }

    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let frame_timer = Timer::start();
        let ctx = ui.ctx().clone();
        ctx.set_visuals(if self.dark { egui::Visuals::dark() } else { egui::Visuals::light() });
        self.poll_jobs();
        // Dropped files (the browser build reads them asynchronously: the web issue).
        #[cfg(not(target_arch = "wasm32"))]
        for file in ctx.input(|i| i.raw.dropped_files.clone()) {
            let name = file.path().display().to_string();
            match file.bytes() {
                Ok(bytes) => self.load_bytes(&ctx, name, bytes),
                Err(e) => self.messages.push(format!("{name}: cannot read the dropped file: {e}")),
            }
        }
        self.ensure_exact(&ctx);
        #[cfg(target_arch = "wasm32")]
        self.step_exact(&ctx);
        self.update_numbers();

        self.lesson_keys(&ctx);
        #[cfg(not(target_arch = "wasm32"))]
        if self.lessons_dir.as_ref().is_some_and(|(_, _, t)| t.seconds() > 1.0) {
            self.reload_lessons();
        }
        if self.lessons_dir_polling() {
            ctx.request_repaint_after(std::time::Duration::from_secs(1));
        }
        if !self.presenter {
            egui::Panel::left("controls").resizable(true).show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.controls_ui(ui, &ctx));
            });
        }
        egui::Panel::right("lesson").resizable(true).default_size(260.0).show(ui, |ui| self.lesson_ui(ui));
        let link = self.link_hash();
        #[cfg(target_arch = "wasm32")]
        if link != self.last_link {
            // replaceState: no hashchange event (which would restart the app).
            if let Some(history) = web_sys::window().and_then(|w| w.history().ok()) {
                let _ = history.replace_state_with_url(&wasm_bindgen::JsValue::NULL, "", Some(&format!("#{link}")));
            }
            self.last_link = link.clone();
        }
        egui::Panel::bottom("status").show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.label(egui::RichText::new(format!("link: #{link}")).small().monospace());
                if ui.small_button("copy").clicked() {
                    ui.ctx().copy_text(format!("#{link}"));
                }
            });
            self.equation_ui(ui);
            self.numbers_ui(ui);
            self.matrices_ui(ui);
            self.shader_ui(ui);
            for job in &self.jobs {
                ui.add(egui::ProgressBar::new(job.fraction()).text(job.what.clone()).show_percentage());
            }
            #[cfg(target_arch = "wasm32")]
            if let Some((job, _, _, _)) = &self.stepping_exact {
                let bar = egui::ProgressBar::new(job.progress() as f32).text("exact irradiance (brute force)");
                ui.add(bar.show_percentage());
            }
            let mut clear = false;
            for m in self.messages.iter().rev().take(3) {
                ui.colored_label(egui::Color32::from_rgb(255, 170, 60), m);
            }
            if !self.messages.is_empty() && ui.small_button("clear messages").clicked() {
                clear = true;
            }
            if clear {
                self.messages.clear();
            }
        });
        if self.figure().is_some() {
            // At most about half the height, so the viewport stays in sight.
            let size = (ui.available_height() * 0.45).clamp(160.0, 420.0);
            egui::Panel::bottom("figure").resizable(true).default_size(size).show(ui, |ui| self.figure_ui(ui));
        }
        if self.spin {
            let dt = ctx.input(|i| i.stable_dt).min(0.1);
            let turned = self.scene.environment_rotation + 0.35 * dt;
            self.scene.environment_rotation =
                (turned + std::f32::consts::PI).rem_euclid(std::f32::consts::TAU) - std::f32::consts::PI;
            ctx.request_repaint();
        }
        egui::CentralPanel::default().show(ui, |ui| self.viewport_ui(ui, frame));
        if !self.jobs.is_empty() {
            ctx.request_repaint_after(std::time::Duration::from_millis(50));
        }
        self.frame_ms = (frame_timer.seconds() * 1e3) as f32;
    }
}

/// How the app opens: a probe and a scene to start from (a lecturer's
/// command line), each defaulting to the embedded probe and an SH scene.
#[derive(Debug, Default)]
pub struct AppStart {
    pub probe: Option<ProbeState>,
    pub effects: Option<Effects>,
    pub mesh: Option<MeshKind>,
    pub order: Option<usize>,
    pub window: Option<WindowChoice>,
    /// Camera yaw and pitch in degrees, and distance.
    pub camera: Option<(f32, f32, f32)>,
    /// Lesson id to open (deep link `lesson=`).
    pub lesson: Option<String>,
    /// Natively: read lessons from this folder and reload on change.
    pub lessons_dir: Option<std::path::PathBuf>,
}

/// The deep link of a scene, the inverse of [`AppStart::from_hash`]: order,
/// window, effects, mesh, camera, and the probe when it is a bundled one.
pub fn link_hash(scene: &Scene, window: WindowChoice, probe: Option<&str>) -> String {
    let window = window.name();
    let c = &scene.camera;
    let mut hash = format!(
        "order={}&window={window}&effects={}&mesh={}&camera={:.0},{:.0},{:.2}",
        scene.order,
        scene.effects.names().join(","),
        scene.mesh.name(),
        c.yaw.to_degrees(),
        c.pitch.to_degrees(),
        c.distance
    );
    let name = probe.and_then(|p| p.rsplit('/').next()).unwrap_or("");
    if crate::assets::BUNDLED_PROBE_NAMES.contains(&name) {
        hash.push_str(&format!("&probe={name}"));
    }
    hash
}

impl AppStart {
    /// Reads a deep link's `#order=2&effects=sh,background&mesh=teapot&window=hann&camera=30,10,3.2`
    /// (camera: yaw and pitch in degrees, distance; `probe=` is the page's, see web/index.html).
    /// Unknown keys and bad values are skipped with a warning in the log:
    /// a bad link opens the default scene, never a crash.
    pub fn from_hash(hash: &str) -> AppStart {
        let mut start = AppStart::default();
        for pair in hash.trim_start_matches('#').split('&').filter(|p| !p.is_empty()) {
            let (key, value) = pair.split_once('=').unwrap_or((pair, ""));
            let ok = match key {
                "order" => value.parse::<usize>().map(|o| start.order = Some(o.min(MAX_ORDER))).is_ok(),
                "effects" => Effects::parse(value).map(|e| start.effects = Some(e)).is_ok(),
                "mesh" => MeshKind::from_name(value).map(|m| start.mesh = Some(m)).is_some(),
                "window" => WindowChoice::from_name(value).map(|w| start.window = Some(w)).is_some(),
                "camera" => {
                    let v: Vec<f32> = value.split(',').filter_map(|x| x.trim().parse().ok()).collect();
                    let ok = v.len() == 3 && v.iter().all(|x| x.is_finite());
                    if ok {
                        start.camera = Some((v[0], v[1], v[2]));
                    }
                    ok
                }
                // Checked against the lessons when the app starts.
                "lesson" => {
                    start.lesson = Some(value.to_string());
                    !value.is_empty()
                }
                // Read by the page before the app starts.
                "probe" => true,
                _ => false,
            };
            if !ok {
                log::warn!("ignoring '{pair}' in the URL hash");
            }
        }
        start
    }
}

/// Opens the native window.
#[cfg(not(target_arch = "wasm32"))]
pub fn run_native(start: AppStart) -> Result<(), String> {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_title("SH Lab")
            .with_drag_and_drop(true),
        ..Default::default()
    };
    eframe::run_native("SH Lab", options, Box::new(move |cc| Ok(Box::new(ShLabApp::new(cc, start)))))
        .map_err(|e| {
            format!("cannot open the window: {e}\n(no display? `shlab render --out x.png` draws headless, or run under xvfb-run)")
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bad_file_is_an_error_naming_it_and_a_good_one_loads() {
        let noop = |_: f64| {};
        match load_job("broken.exr".into(), b"garbage".to_vec())(&noop) {
            JobResult::Probe(Err(message)) => assert!(message.contains("broken.exr"), "{message}"),
            _ => panic!("garbage must not load"),
        }
        match load_job("empty.hdr".into(), Vec::new())(&noop) {
            JobResult::Probe(Err(message)) => assert!(message.contains("empty.hdr") && message.contains("empty")),
            _ => panic!("an empty file must not load"),
        }
        match load_job(crate::assets::DEFAULT_PROBE_NAME.into(), crate::assets::DEFAULT_PROBE.to_vec())(&noop) {
            JobResult::Probe(Ok(state)) => assert_eq!(state.radiance.len(), sh::coefficient_count(MAX_ORDER)),
            _ => panic!("the default probe loads"),
        }
    }

    #[test]
    fn deep_links_set_what_they_name_and_skip_the_rest() {
        let s = AppStart::from_hash("#order=4&effects=sh,background&mesh=teapot");
        assert_eq!((s.order, s.mesh), (Some(4), Some(MeshKind::Teapot)));
        assert_eq!(s.effects, Some(Effects::SH_IRRADIANCE | Effects::BACKGROUND));
        let bad = AppStart::from_hash("#order=lots&effects=glow&zoom=3&mesh=cube&order=99&camera=1,nan,2&window=box");
        assert_eq!(
            (bad.order, bad.effects, bad.mesh, bad.camera, bad.window),
            (Some(MAX_ORDER), None, None, None, None)
        );
        let s = AppStart::from_hash("#window=auto&camera=30,-10.5,4&probe=forest.exr");
        assert_eq!((s.window, s.camera), (Some(WindowChoice::Auto), Some((30.0, -10.5, 4.0))));
        assert!(AppStart::from_hash("").order.is_none());
    }

    #[test]
    fn a_link_reads_back_as_the_scene_it_came_from() {
        let mut scene = Scene {
            order: 5,
            mesh: MeshKind::Torus,
            effects: Effects::ERROR_VIEW | Effects::BUMP,
            ..Default::default()
        };
        scene.camera.yaw = 30f32.to_radians();
        scene.camera.pitch = -12f32.to_radians();
        scene.camera.distance = 4.5;
        let hash = link_hash(&scene, WindowChoice::Sinc4, Some("some/dir/forest.exr"));
        assert!(hash.ends_with("&probe=forest.exr"), "{hash}");
        let back = AppStart::from_hash(&hash);
        assert_eq!(
            (back.order, back.mesh, back.effects, back.window),
            (Some(5), Some(MeshKind::Torus), Some(scene.effects), Some(WindowChoice::Sinc4))
        );
        assert_eq!(back.camera, Some((30.0, -12.0, 4.5)));
        assert!(
            !link_hash(&scene, WindowChoice::None, Some("my-own.exr")).contains("probe="),
            "only bundled probes can be linked"
        );
    }

    /// The lesson keys as a presentation clicker sends them, on the real app
    /// (no GPU: the viewport says so), frame by frame.
    #[test]
    fn clicker_keys_step_through_the_lessons_and_f_toggles_presenter_mode() {
        let ctx = egui::Context::default();
        let cc = eframe::CreationContext::_new_kittest(ctx.clone());
        let mut app = ShLabApp::new(&cc, AppStart { lesson: Some("overview".into()), ..Default::default() });
        let mut frame = eframe::Frame::_new_kittest();
        let mut press = |app: &mut ShLabApp, key: Option<egui::Key>| {
            let events = key
                .map(|key| egui::Event::Key {
                    key,
                    physical_key: None,
                    pressed: true,
                    repeat: false,
                    modifiers: Default::default(),
                })
                .into_iter()
                .collect();
            let input = egui::RawInput {
                screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1280.0, 800.0))),
                events,
                ..Default::default()
            };
            let _ = ctx.run_ui(input, |ui| eframe::App::ui(app, ui, &mut frame));
            app.lesson_id().map(str::to_string)
        };
        let ids = app.lesson_ids();
        assert!(ids.len() >= 20, "{ids:?}");
        assert_eq!(press(&mut app, None).as_deref(), Some("overview"));
        for (i, id) in ids.iter().enumerate().skip(1) {
            let key = if i % 2 == 0 { egui::Key::ArrowRight } else { egui::Key::PageDown };
            assert_eq!(press(&mut app, Some(key)).as_ref(), Some(id), "step {i}");
        }
        // Past the end stays at the end; back steps one at a time.
        assert_eq!(press(&mut app, Some(egui::Key::ArrowRight)).as_ref(), ids.last());
        assert_eq!(press(&mut app, Some(egui::Key::PageUp)).as_ref(), ids.get(ids.len() - 2));
        assert_eq!(press(&mut app, Some(egui::Key::ArrowLeft)).as_ref(), ids.get(ids.len() - 3));
        assert!(!app.presenter);
        press(&mut app, Some(egui::Key::F));
        assert!(app.presenter, "F turns presenter mode on");
        press(&mut app, Some(egui::Key::Escape));
        assert!(!app.presenter, "Escape leaves it");
    }

    #[test]
    fn windows_follow_the_order() {
        let radiance = vec![[1.0; 3]; 9];
        assert_eq!(WindowChoice::Hann.resolve(&radiance, 4, None), Window::Hann(5.0));
        assert_eq!(WindowChoice::None.resolve(&radiance, 4, None), Window::None);
    }
}
