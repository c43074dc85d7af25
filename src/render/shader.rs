//! Shader composition: one WGSL module per [`Effects`] key.
//!
//! The sources in `shaders/` are embedded at build time ([`ShaderSources`];
//! natively in debug builds the renderer rereads them from disk when one
//! changes, see [`super::reload`]). A small
//! preprocessor keeps the lines between `#ifdef A || B` … `#else` …
//! `#endif` whose condition holds for the key's defines (`EFFECT_SH`,
//! `EFFECT_BUMP`, …) and drops the rest, so a variant holds only the code
//! of its effects. naga then parses and validates the result; the same
//! function runs in the app, in `shlab render` and in the tests.
//!
//! The sizes both sides must agree on (lights, SH order and coefficient
//! count) and the error view's colour ramp are not written in WGSL: the
//! [`prelude`] made from the Rust constants comes first in every module.

use super::bindings::Bindings;
use super::error::ShaderError;
use shlab_core::scene::{Effects, MAX_LIGHTS, MAX_ORDER};

/// The error view's colour ramp, from no error to the scale's top: viridis
/// (van der Walt and Smith, matplotlib's `_viridis_data`, CC0), perceptually
/// uniform and readable with the common colour-vision deficiencies. 17 of
/// its 256 entries (0, 16, 32, …, 255 rounded), **sRGB-encoded** as
/// published. The shader and the legend both call for it through
/// [`error_ramp`]; negative irradiance is magenta, a colour viridis never takes.
pub const ERROR_RAMP: [[f32; 3]; 17] = [
    [0.267004, 0.004874, 0.329415],
    [0.282327, 0.094955, 0.417331],
    [0.278826, 0.175490, 0.483397],
    [0.258965, 0.251537, 0.524736],
    [0.229739, 0.322361, 0.545706],
    [0.199430, 0.387607, 0.554642],
    [0.172719, 0.448791, 0.557885],
    [0.149039, 0.508051, 0.557250],
    [0.127568, 0.566949, 0.550556],
    [0.120081, 0.622161, 0.534946],
    [0.153894, 0.680203, 0.504172],
    [0.239374, 0.735588, 0.455688],
    [0.360741, 0.785964, 0.387814],
    [0.506271, 0.828786, 0.300362],
    [0.668054, 0.861999, 0.196293],
    [0.835270, 0.886029, 0.102646],
    [0.993248, 0.906157, 0.143936],
];

/// The ramp's stops as the shader holds them: linear RGB (the render
/// target is sRGB, so the shader writes linear values).
pub fn error_ramp_linear() -> Vec<[f32; 3]> {
    ERROR_RAMP.iter().map(|c| c.map(shlab_core::probe::srgb_to_linear)).collect()
}

/// The error colour for `t` = error / scale top in 0..1, linear RGB, the
/// same piecewise-linear mix of the linear stops as `error_colour` in
/// `shaders/scene.wgsl` (the legend draws with it).
pub fn error_ramp(t: f32) -> [f32; 3] {
    let stops = error_ramp_linear();
    let segments = stops.len() - 1;
    let f = t.clamp(0.0, 1.0) * segments as f32;
    let i = (f.floor() as usize).min(segments - 1);
    let (a, b, w) = (stops[i], stops[i + 1], f - i as f32);
    [a[0] + (b[0] - a[0]) * w, a[1] + (b[1] - a[1]) * w, a[2] + (b[2] - a[2]) * w]
}

/// WGSL constants made from Rust's: `MAX_LIGHTS`, `SH_MAX_ORDER`,
/// `SH_MAX_COEFFICIENTS`, `ERROR_RAMP` and `ERROR_RAMP_STOPS`.
pub fn prelude() -> String {
    let ramp: Vec<String> =
        error_ramp_linear().iter().map(|c| format!("vec3<f32>({:?}, {:?}, {:?})", c[0], c[1], c[2])).collect();
    format!(
        "const MAX_LIGHTS: u32 = {MAX_LIGHTS}u;\nconst SH_MAX_ORDER: u32 = {MAX_ORDER}u;\n\
         const SH_MAX_COEFFICIENTS: u32 = {}u;\nconst ERROR_RAMP_STOPS: u32 = {}u;\n\
         const ERROR_RAMP = array<vec3<f32>, {}>({});\n",
        shlab_core::sh::coefficient_count(MAX_ORDER),
        ERROR_RAMP.len(),
        ERROR_RAMP.len(),
        ramp.join(", ")
    )
}

/// One file of `shaders/`: the unit a change is tracked in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ShaderFile {
    /// Frames, uniforms and texture helpers every module starts with.
    Common,
    /// The SH irradiance evaluation (only in keys that bind the SH uniform).
    Sh,
    /// The scene's mesh and background passes.
    Scene,
    /// The SH irradiance-map pass (GPU vs CPU test, `sh_irradiance_map`).
    IrradianceMap,
    /// The GPU projection onto SH (compute: partial and final sums).
    Project,
    /// The exact irradiance map on the GPU (compute: row arcs over prefix sums).
    Exact,
    /// The error view's exact E per pixel: each pixel's normal (a render pass).
    ExactNormals,
}

impl ShaderFile {
    pub const ALL: [ShaderFile; 7] = [
        ShaderFile::Common,
        ShaderFile::Sh,
        ShaderFile::Scene,
        ShaderFile::IrradianceMap,
        ShaderFile::Project,
        ShaderFile::Exact,
        ShaderFile::ExactNormals,
    ];

    /// Its path from the repository root, as errors name it.
    pub fn path(self) -> &'static str {
        match self {
            ShaderFile::Common => "shaders/common.wgsl",
            ShaderFile::Sh => "shaders/sh.wgsl",
            ShaderFile::Scene => "shaders/scene.wgsl",
            ShaderFile::IrradianceMap => "shaders/irradiance_map.wgsl",
            ShaderFile::Project => "shaders/project.wgsl",
            ShaderFile::Exact => "shaders/exact.wgsl",
            ShaderFile::ExactNormals => "shaders/exact_normals.wgsl",
        }
    }

    /// Its text as embedded at build time.
    pub fn embedded(self) -> &'static str {
        match self {
            ShaderFile::Common => include_str!("../../shaders/common.wgsl"),
            ShaderFile::Sh => include_str!("../../shaders/sh.wgsl"),
            ShaderFile::Scene => include_str!("../../shaders/scene.wgsl"),
            ShaderFile::IrradianceMap => include_str!("../../shaders/irradiance_map.wgsl"),
            ShaderFile::Project => include_str!("../../shaders/project.wgsl"),
            ShaderFile::Exact => include_str!("../../shaders/exact.wgsl"),
            ShaderFile::ExactNormals => include_str!("../../shaders/exact_normals.wgsl"),
        }
    }
}

/// The text of every [`ShaderFile`] the modules are composed from: the
/// embedded one, or one read from disk (hot reload, tests).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShaderSources {
    texts: [std::borrow::Cow<'static, str>; 7],
}

impl Default for ShaderSources {
    fn default() -> Self {
        ShaderSources::embedded()
    }
}

impl ShaderSources {
    /// The texts built into the binary (release, wasm, and the fallback).
    pub fn embedded() -> ShaderSources {
        ShaderSources { texts: ShaderFile::ALL.map(|f| std::borrow::Cow::Borrowed(f.embedded())) }
    }

    /// The text of `file`.
    pub fn get(&self, file: ShaderFile) -> &str {
        &self.texts[file as usize]
    }

    /// Replaces the text of `file`.
    pub fn set(&mut self, file: ShaderFile, text: String) {
        self.texts[file as usize] = std::borrow::Cow::Owned(text);
    }

    /// The files whose text differs from `other`'s.
    pub fn changed_from(&self, other: &ShaderSources) -> Vec<ShaderFile> {
        ShaderFile::ALL.into_iter().filter(|&f| self.get(f) != other.get(f)).collect()
    }

    /// Reads every file from `dir` (the `shaders/` folder); an unreadable
    /// file is an error naming it.
    pub fn read_dir(dir: &std::path::Path) -> Result<ShaderSources, ShaderError> {
        let mut sources = ShaderSources::embedded();
        for file in ShaderFile::ALL {
            let name = file.path().trim_start_matches("shaders/");
            let text = std::fs::read_to_string(dir.join(name)).map_err(|e| ShaderError {
                file: Some(file.path().to_string()),
                line: None,
                message: format!("cannot read: {e}"),
            })?;
            sources.set(file, text);
        }
        Ok(sources)
    }
}

/// Keeps or drops `#ifdef`/`#ifndef`/`#else`/`#endif` blocks. A condition
/// is one name or several joined by `||`. Whole-line comments are dropped,
/// so the output is the code a variant runs. Errors name the line.
pub fn preprocess(source: &str, defines: &[String]) -> Result<String, ShaderError> {
    let mut composed = Composed::default();
    composed.push("", source, defines)?;
    Ok(composed.source)
}

/// A composed module and, for each of its lines, the file and line it came
/// from: naga's errors are reported against the file a person edits.
#[derive(Clone, Debug, Default)]
pub struct Composed {
    pub source: String,
    origins: Vec<(&'static str, usize)>,
}

impl Composed {
    /// Appends `text` (named `file` in messages) after preprocessing it.
    fn push(&mut self, file: &'static str, text: &str, defines: &[String]) -> Result<(), ShaderError> {
        let defined = |cond: &str| cond.split("||").map(str::trim).any(|name| defines.iter().any(|d| d == name));
        // Stack of (this block's condition holds, the enclosing blocks are live).
        let mut stack: Vec<(bool, bool)> = Vec::new();
        for (number, line) in text.lines().enumerate() {
            let at = |message: String| ShaderError {
                file: (!file.is_empty()).then(|| file.to_string()),
                line: Some(number + 1),
                message,
            };
            let trimmed = line.trim_start();
            let live = stack.last().is_none_or(|&(cond, parent)| cond && parent);
            if let Some(cond) = trimmed.strip_prefix("#ifdef ") {
                stack.push((defined(cond), live));
            } else if let Some(cond) = trimmed.strip_prefix("#ifndef ") {
                stack.push((!defined(cond), live));
            } else if trimmed.starts_with("#else") {
                let top = stack.last_mut().ok_or_else(|| at("#else without #ifdef".into()))?;
                top.0 = !top.0;
            } else if trimmed.starts_with("#endif") {
                stack.pop().ok_or_else(|| at("#endif without #ifdef".into()))?;
            } else if trimmed.starts_with('#') {
                return Err(at(format!("unknown directive '{trimmed}'")));
            } else if live && !trimmed.starts_with("//") {
                self.source.push_str(line);
                self.source.push('\n');
                self.origins.push((file, number + 1));
            }
        }
        if !stack.is_empty() {
            return Err(ShaderError {
                file: (!file.is_empty()).then(|| file.to_string()),
                line: None,
                message: format!("{} #ifdef block(s) left open at the end", stack.len()),
            });
        }
        Ok(())
    }

    /// Where line `line` (1-based) of the composed source was written.
    pub fn origin(&self, line: usize) -> Option<(&'static str, usize)> {
        self.origins.get(line.checked_sub(1)?).copied()
    }

    /// Parses and validates with naga; an error starts with the original
    /// `shaders/<file>:<line>:` and then shows naga's report.
    pub fn validate(&self) -> Result<(naga::Module, ShaderStats), ShaderError> {
        validate_with(&self.source, |line| self.origin(line))
    }
}

/// The parts of a module in order, each composed with the same defines.
fn compose(parts: &[(&'static str, &str)], defines: &[String]) -> Result<Composed, ShaderError> {
    let mut composed = Composed::default();
    for (file, text) in parts {
        composed.push(file, text, defines)?;
    }
    Ok(composed)
}

/// The files the scene module of `effects` is composed from, in order.
pub fn scene_files(effects: Effects) -> Vec<ShaderFile> {
    if Bindings::of(effects).sh {
        vec![ShaderFile::Common, ShaderFile::Sh, ShaderFile::Scene]
    } else {
        vec![ShaderFile::Common, ShaderFile::Scene]
    }
}

/// The files of the SH irradiance-map module, in order.
pub const IRRADIANCE_MAP_FILES: [ShaderFile; 3] = [ShaderFile::Common, ShaderFile::Sh, ShaderFile::IrradianceMap];

/// The prelude, then `files` from `sources`, composed with `defines`.
fn compose_files(sources: &ShaderSources, files: &[ShaderFile], defines: &[String]) -> Result<Composed, ShaderError> {
    let prelude = prelude();
    let mut parts = vec![("prelude (src/render/shader.rs)", prelude.as_str())];
    parts.extend(files.iter().map(|&f| (f.path(), sources.get(f))));
    compose(&parts, defines)
}

/// The scene shader (mesh and background) of one key, with its origins.
pub fn scene_module(effects: Effects) -> Result<Composed, ShaderError> {
    scene_module_from(&ShaderSources::embedded(), effects)
}

/// [`scene_module`] composed from `sources`.
pub fn scene_module_from(sources: &ShaderSources, effects: Effects) -> Result<Composed, ShaderError> {
    let mut defines = effects.defines();
    defines.extend(Bindings::of(effects).defines());
    compose_files(sources, &scene_files(effects), &defines)
}

/// The WGSL of the scene shader (mesh and background) for one key.
pub fn scene_source(effects: Effects) -> Result<String, ShaderError> {
    scene_module(effects).map(|c| c.source)
}

/// The SH irradiance-map pass, with its origins.
pub fn irradiance_map_module() -> Result<Composed, ShaderError> {
    irradiance_map_module_from(&ShaderSources::embedded())
}

/// [`irradiance_map_module`] composed from `sources`.
pub fn irradiance_map_module_from(sources: &ShaderSources) -> Result<Composed, ShaderError> {
    let mut defines = vec!["EFFECT_SH".to_string()];
    defines.extend(Bindings::of(Effects::SH_IRRADIANCE).defines());
    compose_files(sources, &IRRADIANCE_MAP_FILES, &defines)
}

/// The WGSL of the SH irradiance-map pass.
pub fn irradiance_map_source() -> Result<String, ShaderError> {
    irradiance_map_module().map(|c| c.source)
}

/// The files of the GPU projection (compute), after its constants.
pub const PROJECT_FILES: [ShaderFile; 1] = [ShaderFile::Project];
/// The files of the GPU exact map (compute), after its constants.
pub const EXACT_FILES: [ShaderFile; 1] = [ShaderFile::Exact];
/// The files of the error view's normal pass, in order (after the prelude).
pub const EXACT_NORMALS_FILES: [ShaderFile; 2] = [ShaderFile::Common, ShaderFile::ExactNormals];

/// A compute module: the sizes it is specialised to (`constants`, WGSL
/// `const` lines made by `by`, the Rust file that names them), then `files`.
fn compute_module(
    sources: &ShaderSources,
    by: &'static str,
    constants: &str,
    files: &[ShaderFile],
) -> Result<Composed, ShaderError> {
    let mut parts = vec![(by, constants)];
    parts.extend(files.iter().map(|&f| (f.path(), sources.get(f))));
    compose(&parts, &[])
}

/// The GPU projection at `order` (its constants: ORDER, COEFFICIENTS, WORKGROUP).
pub fn project_module_from(sources: &ShaderSources, constants: &str) -> Result<Composed, ShaderError> {
    compute_module(sources, "constants (src/render/compute/project.rs)", constants, &PROJECT_FILES)
}

/// The GPU exact map of a probe (its constants: WIDTH, HEIGHT, WORKGROUP).
pub fn exact_module_from(sources: &ShaderSources, constants: &str) -> Result<Composed, ShaderError> {
    compute_module(sources, "constants (src/render/compute/exact.rs)", constants, &EXACT_FILES)
}

/// The error view's normal pass: the prelude, `common` as the exact view
/// composes it, then `exact_normals`.
pub fn exact_normals_module_from(sources: &ShaderSources) -> Result<Composed, ShaderError> {
    compose_files(sources, &EXACT_NORMALS_FILES, &["EFFECT_EXACT".to_string()])
}

/// The texts compute modules are built from now: the embedded ones until a
/// hot reload validates new ones ([`set_compute_sources`]), and a count
/// that grows with each change (a cache built from older texts rebuilds).
static COMPUTE_SOURCES: std::sync::Mutex<(u64, Option<ShaderSources>)> = std::sync::Mutex::new((0, None));

/// The texts for compute modules and their generation.
pub fn compute_sources() -> (u64, ShaderSources) {
    let guard = COMPUTE_SOURCES.lock().unwrap_or_else(|e| e.into_inner());
    (guard.0, guard.1.clone().unwrap_or_default())
}

/// New texts for the compute modules built from now on (a hot reload
/// that validated them).
pub fn set_compute_sources(sources: ShaderSources) {
    let mut guard = COMPUTE_SOURCES.lock().unwrap_or_else(|e| e.into_inner());
    *guard = (guard.0 + 1, Some(sources));
}

/// Composes `parts` (name, text) as the app does: for tests of the error
/// report, with any text.
pub fn compose_parts(parts: &[(&'static str, &str)], defines: &[String]) -> Result<Composed, ShaderError> {
    compose(parts, defines)
}

/// How big a composed shader is: what "only what the scene calls for"
/// saves, shown in the app.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShaderStats {
    /// Non-empty WGSL lines after composition.
    pub wgsl_lines: usize,
    /// naga IR: functions (entry points included).
    pub functions: usize,
    /// naga IR: expressions over all functions.
    pub expressions: usize,
    /// naga IR: global resources (uniforms, textures) the module binds.
    pub bindings: Vec<String>,
}

/// Parses and validates a WGSL module with naga, returning its size.
pub fn validate(source: &str) -> Result<(naga::Module, ShaderStats), ShaderError> {
    validate_with(source, |_| None)
}

/// [`validate`], naming the original file and line of an error through `origin`.
fn validate_with(
    source: &str,
    origin: impl Fn(usize) -> Option<(&'static str, usize)>,
) -> Result<(naga::Module, ShaderStats), ShaderError> {
    let error = |location: Option<naga::SourceLocation>, message: String| {
        let (file, line) = location.and_then(|l| origin(l.line_number as usize)).unzip();
        ShaderError { file: file.map(str::to_string), line, message }
    };
    let module =
        naga::front::wgsl::parse_str(source).map_err(|e| error(e.location(source), e.emit_to_string(source)))?;
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::default())
        .validate(&module)
        .map_err(|e| error(e.location(source), e.emit_to_string(source)))?;
    let expressions = module.functions.iter().map(|(_, f)| f.expressions.len()).sum::<usize>()
        + module.entry_points.iter().map(|e| e.function.expressions.len()).sum::<usize>();
    let bindings = module
        .global_variables
        .iter()
        .filter(|(_, g)| g.binding.is_some())
        .map(|(_, g)| g.name.clone().unwrap_or_default())
        .collect();
    let stats = ShaderStats {
        wgsl_lines: source.lines().filter(|l| !l.trim().is_empty()).count(),
        functions: module.functions.len() + module.entry_points.len(),
        expressions,
        bindings,
    };
    Ok((module, stats))
}
