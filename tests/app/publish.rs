//! Publishing the page (issue 28): the GitHub Pages workflow, which cannot
//! run here, builds the folder with web/build.sh and publishes that same
//! folder; and it passes actionlint where actionlint is installed
//! (`go install github.com/rhysd/actionlint/cmd/actionlint@v1.7.12`; the
//! test looks on PATH, in $GOBIN, $GOPATH/bin and ~/go/bin, and says when
//! it found none).

const WORKFLOW: &str = concat!(repo!(), "/.github/workflows/pages.yml");

fn workflow() -> String {
    std::fs::read_to_string(WORKFLOW).unwrap_or_else(|e| panic!("{WORKFLOW}: {e}"))
}

/// The value of the first `key: value` line whose key is `key`, trimmed.
fn value_of<'a>(text: &'a str, key: &str) -> Option<&'a str> {
    text.lines().find_map(|l| l.trim().strip_prefix(key)?.strip_prefix(':').map(str::trim))
}

#[test]
fn the_pages_workflow_publishes_the_folder_web_build_sh_builds() {
    let text = workflow();
    let build = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("run: bash web/build.sh "))
        .unwrap_or_else(|| panic!("{WORKFLOW} runs no `bash web/build.sh DIR`"));
    let folder = build.trim();
    let upload = text.split("uses: actions/upload-pages-artifact@").nth(1).unwrap_or_default();
    assert_eq!(value_of(upload, "path"), Some(folder), "the artifact uploaded is not the folder built ({folder})");
    for needed in ["actions/upload-pages-artifact@", "actions/deploy-pages@", "pages: write", "id-token: write"] {
        assert!(text.contains(needed), "{WORKFLOW} lacks {needed:?}");
    }
    let on = text.split("\non:").nth(1).unwrap_or_default();
    assert!(
        on.contains("branches: [main]") && on.contains("workflow_dispatch"),
        "publishes on a push to main and by hand"
    );
}

/// actionlint, where it is installed.
fn actionlint() -> Option<std::path::PathBuf> {
    let mut dirs: Vec<std::path::PathBuf> =
        std::env::var_os("PATH").map(|p| std::env::split_paths(&p).collect()).unwrap_or_default();
    dirs.extend(std::env::var_os("GOBIN").map(Into::into));
    dirs.extend(std::env::var_os("GOPATH").map(|p| std::path::PathBuf::from(p).join("bin")));
    dirs.extend(std::env::var_os("HOME").map(|p| std::path::PathBuf::from(p).join("go/bin")));
    dirs.into_iter().map(|d| d.join("actionlint")).find(|p| p.is_file())
}

#[test]
fn the_workflows_pass_actionlint_where_it_is_installed() {
    let Some(lint) = actionlint() else {
        eprintln!(
            "skipped: no actionlint (go install github.com/rhysd/actionlint/cmd/actionlint@v1.7.12 puts it in ~/go/bin)"
        );
        return;
    };
    // Each workflow named, so it runs outside a git checkout too.
    let dir = concat!(repo!(), "/.github/workflows");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "yml" || x == "yaml"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no workflow in {dir}");
    let out = std::process::Command::new(&lint)
        .args(&files)
        .current_dir(repo!())
        .output()
        .unwrap_or_else(|e| panic!("{}: {e}", lint.display()));
    let said = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "actionlint ({}) found problems:\n{said}", lint.display());
    eprintln!("actionlint {}: no problems in .github/workflows", lint.display());
}
