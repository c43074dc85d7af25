//! A test that needs the process to itself, in one test binary: one that
//! sets the process-wide allocation limit or panic hook, or measures the
//! process's memory. [`isolated`] runs the test's body in a child process
//! of this binary that runs that one test and nothing else; in the parent
//! it only waits for the child and reports its output.

use std::process::Command;

/// Set in the child: the full name of the one test it runs.
pub const CHILD: &str = "SHLAB_ISOLATED_TEST";

/// Whether this process is the child running `test` (its name as libtest
/// lists it, e.g. `fuzz::mutated_inputs_never_panic`).
pub fn is_child(test: &str) -> bool {
    std::env::var(CHILD).is_ok_and(|t| t == test)
}

/// The name libtest gives the test `name` of `module` (a `module_path!()`,
/// which starts with the crate's name where libtest's names do not).
pub fn test_name(module: &str, name: &str) -> String {
    match module.split_once("::") {
        Some((_, path)) => format!("{path}::{name}"),
        None => name.to_string(),
    }
}

/// Runs `body` alone in a child process (see the module doc). `module` is
/// the test's `module_path!()`, `name` its function's name.
pub fn isolated(module: &str, name: &str, body: impl FnOnce()) {
    let test = test_name(module, name);
    if is_child(&test) {
        body();
        return;
    }
    let exe = std::env::current_exe().expect("the test binary");
    let out = Command::new(exe)
        .args(["--exact", &test, "--include-ignored", "--nocapture", "--test-threads=1"])
        .env(CHILD, &test)
        .output()
        .unwrap_or_else(|e| panic!("{test}: could not start its own process: {e}"));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    print!("{stdout}");
    eprint!("{stderr}");
    assert!(out.status.success(), "{test} failed in its own process ({}):\n{stdout}\n{stderr}", out.status);
    // A name that matched nothing would pass silently: the child ran it.
    assert!(stdout.contains("1 passed"), "{test}: its own process ran no test:\n{stdout}");
}
