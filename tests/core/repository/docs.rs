//! The documents stay true to the repository: every relative link in the
//! Markdown documents resolves to a file or folder inside it, and the
//! README stays a short front door whose first code block holds the two
//! commands that work on a fresh machine.

use std::path::{Component, Path, PathBuf};

/// The README is a front door: past this many lines it is a manual again.
const README_MAX_LINES: usize = 200;

/// Fewer links than this in all the documents means the parser missed most
/// of the real ones (the documents hold about seventy).
const MIN_LINKS: usize = 40;

/// The two commands the README's first code block must hold: the app and the tests.
const FIRST_COMMANDS: [&str; 2] = ["cargo run --release", "bash .ci/check"];

/// The repository's root (this test binary belongs to src/core).
fn root() -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).to_path_buf()
}

/// A link as written in a document.
#[derive(Debug, Clone, PartialEq)]
struct Link {
    /// 1-based line of the document.
    line: usize,
    target: String,
}

/// What is wrong with one link.
#[derive(Debug, Clone, PartialEq)]
enum Problem {
    /// Resolves to nothing that exists.
    Broken { line: usize, target: String },
    /// Joined to the document's folder, it leaves the repository.
    Outside { line: usize, target: String },
}

/// Whether a line opens or closes a fenced code block: its fence character
/// and length (``` or ~~~, three or more).
fn fence(line: &str) -> Option<(char, usize)> {
    let trimmed = line.trim_start();
    if line.len() - trimmed.len() > 3 {
        return None;
    }
    let c = trimmed.chars().next()?;
    if c != '`' && c != '~' {
        return None;
    }
    let n = trimmed.chars().take_while(|&x| x == c).count();
    (n >= 3).then_some((c, n))
}

/// Whether `line` closes the block that the fence `open` opened: the same
/// character, at least as many, and nothing after them.
fn closes(open: (char, usize), line: &str) -> bool {
    fence(line).is_some_and(|(c, n)| c == open.0 && n >= open.1 && line.trim().chars().all(|x| x == c))
}

/// The lines outside fenced code blocks, with their 1-based numbers.
fn prose_lines(text: &str) -> Vec<(usize, &str)> {
    let mut open: Option<(char, usize)> = None;
    let mut lines = Vec::new();
    for (i, line) in text.lines().enumerate() {
        match open {
            Some(f) if closes(f, line) => open = None,
            Some(_) => {}
            None => match fence(line) {
                Some(f) => open = Some(f),
                None => lines.push((i + 1, line)),
            },
        }
    }
    lines
}

/// The first fenced code block's text, if there is one.
fn first_code_block(text: &str) -> Option<String> {
    let mut open: Option<(char, usize)> = None;
    let mut body = Vec::new();
    for line in text.lines() {
        match open {
            Some(f) if closes(f, line) => return Some(body.join("\n")),
            Some(_) => body.push(line),
            None => open = fence(line),
        }
    }
    None
}

/// Blanks out inline code spans (`...`, ``...``) so a link inside one is not
/// taken for a link; byte positions stay where they were.
fn without_code_spans(line: &str) -> String {
    let bytes = line.as_bytes();
    let mut out = bytes.to_vec();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] != b'`' {
            i += 1;
            continue;
        }
        let n = bytes[i..].iter().take_while(|&&b| b == b'`').count();
        let fence = &line[i..i + n];
        match line[i + n..].find(fence) {
            Some(end) => {
                let stop = i + n + end + n;
                out[i..stop].fill(b' ');
                i = stop;
            }
            None => i += n,
        }
    }
    // Only ASCII bytes were replaced by ASCII spaces, so this stays UTF-8.
    String::from_utf8(out).unwrap_or_default()
}

/// The index just past the `]` that closes the `[` at `open`, nesting counted.
fn closing_bracket(bytes: &[u8], open: usize) -> Option<usize> {
    let mut depth = 0usize;
    let mut i = open;
    while i < bytes.len() {
        match bytes[i] {
            b'\\' => i += 1,
            b'[' => depth += 1,
            b']' => {
                depth -= 1;
                if depth == 0 {
                    return Some(i + 1);
                }
            }
            _ => {}
        }
        i += 1;
    }
    None
}

/// The text between the `(` at `open` and its matching `)`, nesting counted.
fn parenthesised(line: &str, open: usize) -> Option<&str> {
    let bytes = line.as_bytes();
    let mut depth = 0usize;
    for (i, &b) in bytes.iter().enumerate().skip(open) {
        match b {
            b'(' => depth += 1,
            b')' => {
                depth -= 1;
                if depth == 0 {
                    return Some(&line[open + 1..i]);
                }
            }
            _ => {}
        }
    }
    None
}

/// Every Markdown link `[text](target)`, image `![alt](target)` and
/// reference definition `[label]: target` outside fenced code blocks and
/// inline code spans.
fn links(text: &str) -> Vec<Link> {
    let mut found = Vec::new();
    for (number, raw) in prose_lines(text) {
        let line = without_code_spans(raw);
        let bytes = line.as_bytes();
        // A reference definition: `[label]: target` at the start of a line.
        let trimmed = line.trim_start();
        if trimmed.starts_with('[')
            && let Some(close) = trimmed.find("]:")
            && !trimmed[..close].contains("](")
        {
            if let Some(target) = trimmed[close + 2..].split_whitespace().next() {
                found.push(Link { line: number, target: target.to_string() });
            }
            continue;
        }
        for (open, &byte) in bytes.iter().enumerate() {
            if byte != b'[' || (open > 0 && bytes[open - 1] == b'\\') {
                continue;
            }
            let Some(after) = closing_bracket(bytes, open) else { continue };
            if bytes.get(after) != Some(&b'(') {
                continue;
            }
            let Some(inner) = parenthesised(&line, after) else { continue };
            let inner = inner.trim();
            // `<target with spaces>` or `target "title"`.
            let target = match inner.strip_prefix('<').and_then(|t| t.split_once('>')) {
                Some((t, _)) => t,
                None => inner.split_whitespace().next().unwrap_or(""),
            };
            found.push(Link { line: number, target: target.to_string() });
        }
    }
    found
}

/// The part of a target that names a file in the repository, or None for
/// links that are not checked here (web addresses, mail, anchors).
fn local_path(target: &str) -> Option<&str> {
    let lower = target.to_ascii_lowercase();
    if lower.starts_with("http://") || lower.starts_with("https://") || lower.starts_with("mailto:") {
        return None;
    }
    if target.is_empty() || target.starts_with('#') {
        return None;
    }
    Some(target.split('#').next().unwrap_or(target))
}

/// `target` joined to the folder of `doc` (both relative to `root`), as a
/// path relative to `root`; None when it climbs out of the root or is absolute.
fn resolve(doc: &Path, target: &str) -> Option<PathBuf> {
    if target.starts_with('/') || Path::new(target).is_absolute() {
        return None;
    }
    let mut parts: Vec<std::ffi::OsString> = Vec::new();
    let folder = doc.parent().unwrap_or(Path::new(""));
    for component in folder.components().chain(Path::new(target).components()) {
        match component {
            Component::Normal(part) => parts.push(part.to_os_string()),
            Component::CurDir => {}
            Component::ParentDir => {
                parts.pop()?;
            }
            Component::RootDir | Component::Prefix(_) => return None,
        }
    }
    Some(parts.iter().collect())
}

/// The problems of every checked link in `text`, the document at `doc`
/// (relative to `root`), and how many links were checked.
fn check(root: &Path, doc: &Path, text: &str) -> (Vec<Problem>, usize) {
    let mut problems = Vec::new();
    let mut checked = 0;
    for Link { line, target } in links(text) {
        let Some(path) = local_path(&target) else { continue };
        checked += 1;
        match resolve(doc, path) {
            None => problems.push(Problem::Outside { line, target }),
            Some(relative) if !root.join(&relative).exists() => problems.push(Problem::Broken { line, target }),
            Some(_) => {}
        }
    }
    (problems, checked)
}

/// Every `.md` file under `dir` (relative to `root`), recursively, that
/// `keep` accepts by its file name.
fn markdown_under(root: &Path, dir: &str, keep: &dyn Fn(&str) -> bool) -> Vec<PathBuf> {
    let mut found = Vec::new();
    let mut stack = vec![PathBuf::from(dir)];
    while let Some(folder) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(root.join(&folder)) else { continue };
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            let relative = folder.join(&name);
            if entry.file_type().is_ok_and(|t| t.is_dir()) {
                stack.push(relative);
            } else if name.ends_with(".md") && keep(&name) {
                found.push(relative);
            }
        }
    }
    found.sort();
    found
}

/// The documents whose links are checked, relative to the root.
fn documents(root: &Path) -> Vec<PathBuf> {
    let mut docs: Vec<PathBuf> =
        ["README.md", "ARCHITECTURE.md", "lessons/README.md", "tests/README.md"].iter().map(PathBuf::from).collect();
    docs.extend(markdown_under(root, "docs", &|_| true));
    docs.extend(markdown_under(root, "assets", &|name| name == "README.md"));
    docs
}

fn read(root: &Path, doc: &Path) -> String {
    std::fs::read_to_string(root.join(doc)).unwrap_or_else(|e| panic!("{}: {e}", doc.display()))
}

#[test]
fn every_relative_link_in_the_documents_resolves_inside_the_repository() {
    let root = root();
    let docs = documents(&root);
    assert!(docs.iter().any(|d| d.starts_with("docs")), "no document found under docs/");
    let mut messages = Vec::new();
    let mut total = 0;
    for doc in &docs {
        let (problems, checked) = check(&root, doc, &read(&root, doc));
        total += checked;
        for problem in problems {
            messages.push(match problem {
                Problem::Broken { line, target } => format!("{}:{line}: broken link '{target}'", doc.display()),
                Problem::Outside { line, target } => {
                    format!("{}:{line}: link '{target}' points outside the repository", doc.display())
                }
            });
        }
    }
    assert!(messages.is_empty(), "{}", messages.join("\n"));
    assert!(
        total >= MIN_LINKS,
        "only {total} relative links in {} documents (at least {MIN_LINKS} expected)",
        docs.len()
    );
}

#[test]
fn the_readme_is_a_short_front_door_that_starts_with_the_two_commands() {
    let text = read(&root(), Path::new("README.md"));
    let lines = text.lines().count();
    assert!(lines <= README_MAX_LINES, "README.md has {lines} lines (at most {README_MAX_LINES})");
    assert_eq!(front_door_problems(&text), Vec::<String>::new());
}

/// What the README's first code block lacks of [`FIRST_COMMANDS`].
fn front_door_problems(text: &str) -> Vec<String> {
    let Some(block) = first_code_block(text) else { return vec!["no fenced code block".to_string()] };
    FIRST_COMMANDS
        .iter()
        .filter(|command| !block.lines().any(|l| l.trim() == **command || l.trim().starts_with(&format!("{command} "))))
        .map(|command| format!("the first code block lacks `{command}`"))
        .collect()
}

/// The checker itself can fail: a made-up document with one link of each
/// kind reports exactly the broken and the escaping ones, at their lines.
#[test]
fn a_made_up_document_with_broken_links_is_reported() {
    let root = root();
    let text = "# Made up\n\
                [fine](../README.md) and [with a fragment](../README.md#the-app), [a folder](../lessons/)\n\
                [broken](no-such-file.md)\n\
                ![missing image](no-such-picture.png)\n\
                ```\n\
                [in a fence](not-checked.md)\n\
                ```\n\
                `[in code](not-checked-either.md)` [web](https://example.com/x.md) [anchor](#made-up)\n\
                [out](../../outside.md) [title](../ARCHITECTURE.md \"a title\")\n\
                [label]: also-missing.md\n";
    let (problems, checked) = check(&root, Path::new("docs/made-up.md"), text);
    assert_eq!(
        problems,
        vec![
            Problem::Broken { line: 3, target: "no-such-file.md".into() },
            Problem::Broken { line: 4, target: "no-such-picture.png".into() },
            Problem::Outside { line: 9, target: "../../outside.md".into() },
            Problem::Broken { line: 10, target: "also-missing.md".into() },
        ]
    );
    assert_eq!(checked, 8, "fence, code span, web address and anchor are not checked");
}

#[test]
fn a_readme_without_the_two_commands_first_is_reported() {
    let good = "# X\n\n```\ncargo run --release\nbash .ci/check\n```\n";
    assert!(front_door_problems(good).is_empty());
    let late = "# X\n\n```\ncargo run --release\n```\n\n```\nbash .ci/check\n```\n";
    assert_eq!(front_door_problems(late), vec!["the first code block lacks `bash .ci/check`".to_string()]);
    assert_eq!(front_door_problems("# X\n"), vec!["no fenced code block".to_string()]);
}

#[test]
fn nested_images_and_parentheses_are_links_too() {
    let found = links("[![badge](a.png)](b.md) [f(x)](c.md) [p](d_(1).md) \\[not](e.md)");
    let targets: Vec<&str> = found.iter().map(|l| l.target.as_str()).collect();
    assert_eq!(targets, vec!["b.md", "a.png", "c.md", "d_(1).md"]);
}
