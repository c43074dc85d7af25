//! What no compiler checks, checked on the code itself: the web page keeps
//! no list of the bundled probes (the wasm hands it
//! `assets::BUNDLED_PROBE_NAMES`). Comments are removed first, so neither
//! check can pass or fail on a comment.

use std::path::Path;

fn read(file: &str) -> String {
    std::fs::read_to_string(Path::new(repo!()).join(file)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// The code of a JavaScript, HTML or Rust file without its comments
/// (`//` to the end of the line, `/* … */`, `<!-- … -->`), keeping string
/// literals ("…", '…', `…`) whole so a `//` inside one is not taken for a
/// comment. A Rust lifetime's quote is taken for a one-character string
/// only when it closes within two characters.
fn without_comments(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut code = String::new();
    let mut i = 0;
    let starts = |i: usize, s: &str| s.chars().enumerate().all(|(k, c)| chars.get(i + k) == Some(&c));
    while i < chars.len() {
        let c = chars[i];
        if starts(i, "//") {
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
        } else if starts(i, "/*") || starts(i, "<!--") {
            let end = if c == '/' { "*/" } else { "-->" };
            while i < chars.len() && !starts(i, end) {
                i += 1;
            }
            i += end.len();
        } else if c == '"' || c == '`' || (c == '\'' && chars.get(i + 2..i + 4).is_some_and(|s| s.contains(&'\''))) {
            code.push(c);
            i += 1;
            while i < chars.len() && chars[i] != c {
                if chars[i] == '\\' {
                    code.push(chars[i]);
                    i += 1;
                }
                if let Some(&ch) = chars.get(i) {
                    code.push(ch);
                }
                i += 1;
            }
            if i < chars.len() {
                code.push(c);
            }
            i += 1;
        } else {
            code.push(c);
            i += 1;
        }
    }
    code
}

#[test]
fn the_web_page_keeps_no_list_of_probe_names() {
    for file in ["web/index.html", "web/app.js", "web/worker.js"] {
        let code = without_comments(&read(file));
        for name in shlab_core::assets::BUNDLED_PROBE_NAMES {
            assert!(!code.contains(name), "{file} names {name}: the list lives in src/core/assets.rs only");
        }
    }
    let app = without_comments(&read("web/app.js"));
    assert!(app.contains(".bundled_probe_names()"), "web/app.js asks the wasm for the names in its code");
    let web = without_comments(&read("src/app/web/mod.rs"));
    assert!(
        web.contains("fn bundled_probe_names") && web.contains("assets::BUNDLED_PROBE_NAMES"),
        "the wasm's bundled_probe_names hands out the assets' list in its code"
    );
}

#[test]
fn comments_are_removed_and_strings_kept() {
    let js = "let a = \"http://x\"; // names sunrise.exr\n/* city.exr */ f('//'); <!-- forest.exr -->b";
    assert_eq!(without_comments(js), "let a = \"http://x\"; \n f('//'); b");
    let rust = "fn f<'a>(x: &'a str) { g(\"//\") } // BUNDLED_PROBE_NAMES\n/// doc BUNDLED_PROBE_NAMES\nh()";
    let code = without_comments(rust);
    assert!(!code.contains("BUNDLED_PROBE_NAMES"), "{code}");
    assert!(code.contains("g(\"//\")") && code.contains("h()"), "{code}");
}
