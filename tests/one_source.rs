//! One source for each fact, checked on the sources themselves: the web
//! page keeps no list of the bundled probes (the wasm hands it
//! `assets::BUNDLED_PROBE_NAMES`), and no file under src/ grows past the
//! size a reader takes in at once.

use std::path::{Path, PathBuf};

/// Lines a source file in src/ may have (issue 9: split along the seams beyond).
const MAX_SOURCE_LINES: usize = 600;

fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The code of a JavaScript or HTML file without its comments.
fn without_comments(text: &str) -> String {
    let mut code = String::new();
    let mut rest = text;
    while let Some(start) = rest.find("<!--") {
        code.push_str(&rest[..start]);
        rest = rest[start..].find("-->").map_or("", |end| &rest[start + end + 3..]);
    }
    code.push_str(rest);
    code.lines().filter(|l| !l.trim_start().starts_with("//")).collect::<Vec<_>>().join("\n")
}

#[test]
fn the_web_page_keeps_no_list_of_probe_names() {
    for file in ["web/index.html", "web/app.js", "web/worker.js"] {
        let text = std::fs::read_to_string(repo().join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        let code = without_comments(&text);
        for name in shlab::assets::BUNDLED_PROBE_NAMES {
            assert!(!code.contains(name), "{file} names {name}: the list lives in src/assets.rs only");
        }
    }
    let app = std::fs::read_to_string(repo().join("web/app.js")).expect("web/app.js");
    assert!(app.contains("bundled_probe_names()"), "the page asks the wasm for the names");
    let web = std::fs::read_to_string(repo().join("src/web.rs")).expect("src/web.rs");
    assert!(web.contains("BUNDLED_PROBE_NAMES"), "the wasm hands out the assets' list");
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())).flatten() {
        let path = entry.path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn no_source_file_is_over_600_lines() {
    let mut files = Vec::new();
    rust_files(&repo().join("src"), &mut files);
    assert!(files.len() > 40, "found only {} files", files.len());
    let long: Vec<String> = files
        .iter()
        .filter_map(|f| {
            let lines = std::fs::read_to_string(f).ok()?.lines().count();
            (lines > MAX_SOURCE_LINES).then(|| format!("{} ({lines})", f.strip_prefix(repo()).unwrap_or(f).display()))
        })
        .collect();
    assert!(long.is_empty(), "over {MAX_SOURCE_LINES} lines: {long:?}");
}
