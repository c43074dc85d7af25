//! The browser entry point: `WebHandle` is what web/index.html drives.
//!
//! index.html asks `navigator.gpu` for an adapter first and passes the
//! result as `backend`: "webgpu" when one is there, "webgl" otherwise or
//! when the URL says `?backend=webgl`. The same `ShLabApp` runs as natively.

use crate::app::{AppStart, ShLabApp};
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
pub struct WebHandle {
    runner: eframe::WebRunner,
}

impl std::fmt::Debug for WebHandle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("WebHandle")
    }
}

#[wasm_bindgen]
impl WebHandle {
    #[wasm_bindgen(constructor)]
    #[expect(clippy::new_without_default)]
    pub fn new() -> Self {
        eframe::WebLogger::init(log::LevelFilter::Warn).ok();
        WebHandle { runner: eframe::WebRunner::new() }
    }

    /// Starts the app on `canvas` with backend "webgpu" or "webgl".
    #[wasm_bindgen]
    pub async fn start(&self, canvas: web_sys::HtmlCanvasElement, backend: String) -> Result<(), JsValue> {
        let mut options = eframe::WebOptions::default();
        if let eframe::egui_wgpu::WgpuSetup::CreateNew(create) = &mut options.wgpu_options.wgpu_setup {
            create.instance_descriptor.backends =
                if backend == "webgl" { wgpu::Backends::GL } else { wgpu::Backends::BROWSER_WEBGPU };
        }
        let start = AppStart::from_hash(&web_sys::window().and_then(|w| w.location().hash().ok()).unwrap_or_default());
        self.runner.start(canvas, options, Box::new(|cc| Ok(Box::new(ShLabApp::new(cc, start))))).await
    }

    /// Which backend and adapter the app runs on, for the page and tests.
    #[wasm_bindgen]
    pub fn backend(&self) -> String {
        self.runner.app_mut::<ShLabApp>().map(|app| app.adapter_name().to_string()).unwrap_or_default()
    }

    /// Loads a probe from file bytes (file input, drop or fetch). A bad file
    /// shows a message and the previous probe stays.
    #[wasm_bindgen]
    pub fn load_probe(&self, name: String, bytes: Vec<u8>) {
        if let Some(mut app) = self.runner.app_mut::<ShLabApp>() {
            app.open_probe_bytes(name, bytes);
        }
    }

    /// The probe shown now.
    #[wasm_bindgen]
    pub fn probe_name(&self) -> String {
        self.runner.app_mut::<ShLabApp>().map(|app| app.probe_name().to_string()).unwrap_or_default()
    }

    /// The messages the app shows, newest last, one per line.
    #[wasm_bindgen]
    pub fn messages(&self) -> String {
        self.runner.app_mut::<ShLabApp>().map(|app| app.messages().join("\n")).unwrap_or_default()
    }

    #[wasm_bindgen]
    pub fn has_panicked(&self) -> bool {
        self.runner.has_panicked()
    }

    #[wasm_bindgen]
    pub fn panic_message(&self) -> Option<String> {
        self.runner.panic_summary().map(|s| s.message())
    }
}
