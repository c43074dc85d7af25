//! Shader hot reload: natively in debug builds the renderer rereads
//! `shaders/` when a file in it changes and rebuilds only the pipelines
//! composed from a changed file, as `--lessons DIR` does for lessons.
//! Release builds and the browser keep the texts embedded at build time.
//!
//! A file that does not compose or validate keeps the previous pipelines
//! and is reported once, at the file and line a person edits
//! ([`ShaderError`]). The rule "which pipeline reads which file" is
//! [`affected`]; [`Renderer::reload_shaders`] applies it to new texts, and
//! [`ShaderWatch`] says when the folder changed.

use super::error::ShaderError;
use super::shader::{
    self, EXACT_FILES, EXACT_NORMALS_FILES, IRRADIANCE_MAP_FILES, PROJECT_FILES, ShaderFile, ShaderSources,
};
use super::{Renderer, pipelines};
use shlab_core::scene::Effects;

/// The pipelines a change rebuilds.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Rebuild {
    /// Scene variants (mesh and background) by key, in key order.
    pub scene: Vec<Effects>,
    /// The SH irradiance-map pass.
    pub irradiance_map: bool,
    /// The compute modules (GPU projection, GPU exact map, the error
    /// view's normal pass): validated now, built from the new texts the
    /// next time each is needed.
    pub compute: bool,
}

impl Rebuild {
    /// Nothing to rebuild.
    pub fn is_empty(&self) -> bool {
        self.scene.is_empty() && !self.irradiance_map && !self.compute
    }
}

/// Which of the `built` pipelines read one of the `changed` files: a scene
/// variant reads `common`, `scene` and (when its key binds SH) `sh`; the
/// irradiance map reads `common`, `sh` and `irradiance_map`; the compute
/// modules read `project`, `exact`, and `common` with `exact_normals`.
pub fn affected(
    changed: &[ShaderFile],
    built: impl IntoIterator<Item = Effects>,
    irradiance_map_built: bool,
) -> Rebuild {
    let reads = |files: &[ShaderFile]| files.iter().any(|f| changed.contains(f));
    let mut scene: Vec<Effects> = built.into_iter().filter(|&key| reads(&shader::scene_files(key))).collect();
    scene.sort();
    scene.dedup();
    let compute = reads(&PROJECT_FILES) || reads(&EXACT_FILES) || reads(&EXACT_NORMALS_FILES);
    Rebuild { scene, irradiance_map: irradiance_map_built && reads(&IRRADIANCE_MAP_FILES), compute }
}

/// Composes and validates every compute module from `sources` (the
/// projection at order 2, the exact map of a small probe, the normal
/// pass): a change that breaks one is reported at its file and line.
pub fn validate_compute(sources: &ShaderSources) -> Result<(), ShaderError> {
    shader::project_module_from(sources, &crate::compute::project_constants(2))?.validate()?;
    shader::exact_module_from(sources, &crate::compute::exact_constants(64, 32))?.validate()?;
    shader::exact_normals_module_from(sources)?.validate()?;
    Ok(())
}

impl Renderer {
    /// The shader texts the pipelines are built from.
    pub fn shader_sources(&self) -> &ShaderSources {
        &self.sources
    }

    /// Rebuilds the pipelines that read a file whose text `sources`
    /// changes, all or none: on the first error every pipeline and the
    /// previous texts stay, and the error names the original file and line.
    pub fn reload_shaders(&mut self, sources: ShaderSources) -> Result<Rebuild, ShaderError> {
        let changed = sources.changed_from(&self.sources);
        let rebuild = affected(&changed, self.variants.keys().copied(), self.irradiance_map.is_some());
        let mut variants = Vec::with_capacity(rebuild.scene.len());
        for &key in &rebuild.scene {
            variants.push(pipelines::build_variant(&self.device, &sources, key)?);
        }
        let irradiance_map =
            if rebuild.irradiance_map { Some(pipelines::build_irradiance_map(&self.device, &sources)?) } else { None };
        if rebuild.compute {
            validate_compute(&sources)?;
        }
        // Every module composed and validated: swap them in.
        for variant in variants {
            // A new layout object: its bind group is made again on next use.
            self.bind_groups.remove(&variant.effects);
            self.variants.insert(variant.effects, variant);
        }
        if irradiance_map.is_some() {
            self.irradiance_map = irradiance_map;
        }
        if rebuild.compute {
            shader::set_compute_sources(sources.clone());
        }
        self.sources = sources;
        Ok(rebuild)
    }

    /// Watches `dir` (a `shaders/` folder) from now on: each
    /// [`Renderer::render`] rereads it when a file changed, at most about
    /// once a second. Debug builds watch the repository's own folder
    /// natively (the browser has no folder: a watch there never finds one).
    pub fn watch_shaders(&mut self, dir: std::path::PathBuf) {
        self.watch = Some(ShaderWatch::new(dir));
    }

    /// Whether a shader folder is watched (the app then repaints about once a second).
    pub fn watching_shaders(&self) -> bool {
        self.watch.is_some()
    }

    /// Rereads the watched folder if it changed and rebuilds what it
    /// affects; Ok(None) when nothing was reread.
    pub fn poll_shader_files(&mut self) -> Result<Option<Rebuild>, ShaderError> {
        if let Some(sources) = self.watch.as_mut().map(ShaderWatch::poll).transpose()?.flatten() {
            return self.reload_shaders(sources).map(Some);
        }
        Ok(None)
    }
}

/// How often the watched folder's file times are read, in seconds.
const POLL_INTERVAL_SECONDS: f64 = 1.0;

/// A `shaders/` folder and the newest file time seen in it.
#[derive(Debug)]
pub struct ShaderWatch {
    dir: std::path::PathBuf,
    /// Newest modification time of the files, when last read.
    seen: Option<std::time::SystemTime>,
    checked: Option<shlab_core::platform::Timer>,
}

impl ShaderWatch {
    /// Watches `dir`; the first [`ShaderWatch::poll`] reads it.
    pub fn new(dir: std::path::PathBuf) -> ShaderWatch {
        ShaderWatch { dir, seen: None, checked: None }
    }

    /// The repository's `shaders/` folder, if it is there (debug builds
    /// run from a checkout).
    pub fn repository() -> Option<ShaderWatch> {
        let dir = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shaders"));
        dir.is_dir().then(|| ShaderWatch::new(dir.to_path_buf()))
    }

    /// New texts when a file changed since the last read (checked at most
    /// once per [`POLL_INTERVAL_SECONDS`]); an unreadable file is an error, and is
    /// not retried until a file changes again.
    pub fn poll(&mut self) -> Result<Option<ShaderSources>, ShaderError> {
        if self.checked.is_some_and(|t| t.seconds() < POLL_INTERVAL_SECONDS) {
            return Ok(None);
        }
        self.poll_now()
    }

    /// [`ShaderWatch::poll`] without the interval (tests).
    pub fn poll_now(&mut self) -> Result<Option<ShaderSources>, ShaderError> {
        self.checked = Some(shlab_core::platform::Timer::start());
        let newest = ShaderFile::ALL
            .iter()
            .filter_map(|f| std::fs::metadata(self.dir.join(f.path().trim_start_matches("shaders/"))).ok())
            .filter_map(|m| m.modified().ok())
            .max();
        if newest.is_none() || newest == self.seen {
            return Ok(None);
        }
        self.seen = newest;
        ShaderSources::read_dir(&self.dir).map(Some)
    }
}
