//! What can go wrong in the renderer, as values a caller can match: no
//! adapter, no device, a shader that does not compose or validate (with
//! the original file and line), a readback that failed.

use std::fmt;

/// A shader that does not compose (an `#ifdef` left open) or that naga
/// rejects, located in the file a person edits, not in the composed module.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShaderError {
    /// The original file, e.g. `shaders/sh.wgsl` (None for a bare source).
    pub file: Option<String>,
    /// 1-based line in that file, where known.
    pub line: Option<usize>,
    /// The preprocessor's message or naga's report.
    pub message: String,
}

impl fmt::Display for ShaderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (&self.file, self.line) {
            (Some(file), Some(line)) => write!(f, "{file}:{line}: {}", self.message),
            (Some(file), None) => write!(f, "{file}: {}", self.message),
            (None, Some(line)) => write!(f, "line {line}: {}", self.message),
            (None, None) => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for ShaderError {}

/// Why the renderer could not draw or read back.
#[derive(Debug)]
pub enum RenderError {
    /// No GPU adapter at all (headless: install Mesa's lavapipe).
    NoAdapter { reason: String },
    /// An adapter, but its device did not open.
    NoDevice { adapter: String, reason: String },
    /// A shader variant did not compose or validate.
    Shader(ShaderError),
    /// Copying a texture back to the CPU failed.
    Readback { reason: String },
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenderError::NoAdapter { reason } => {
                write!(f, "no GPU adapter (install mesa-vulkan-drivers for lavapipe): {reason}")
            }
            RenderError::NoDevice { adapter, reason } => write!(f, "cannot open the GPU device {adapter}: {reason}"),
            RenderError::Shader(e) => write!(f, "{e}"),
            RenderError::Readback { reason } => write!(f, "GPU readback failed: {reason}"),
        }
    }
}

impl std::error::Error for RenderError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            RenderError::Shader(e) => Some(e),
            _ => None,
        }
    }
}

impl From<ShaderError> for RenderError {
    fn from(e: ShaderError) -> Self {
        RenderError::Shader(e)
    }
}
