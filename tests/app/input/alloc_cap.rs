//! Memory bounded by design: under a global allocator that refuses to let
//! the process hold more than [`CAP`] (so no single allocation can be
//! larger), every file in tests/data/bad/ and headers claiming the largest
//! sizes are refused or read within the cap. A refused allocation aborts
//! the process, so a decoder that tries one fails this test. The allocator
//! is the `cap` crate's, which keeps `unsafe_code` forbidden here.
//!
//! The fuzz test (fuzz.rs) runs every fuzz case under the same cap. The
//! limit is the process's, so each test here runs in a process of its own
//! (`isolated`): no other test's allocations count against it.

use crate::fuzz_cases;
use crate::isolated::isolated;

/// 1 GiB for everything the process holds, as exrs's allocation test caps it.
const CAP: usize = 1 << 30;

#[test]
fn every_bad_file_is_handled_within_the_cap() {
    isolated(module_path!(), "every_bad_file_is_handled_within_the_cap", || {
        crate::ALLOCATOR.set_limit(CAP).expect("the test process holds less than the cap");
        handle_every_bad_file();
    });
}

fn handle_every_bad_file() {
    let files = fuzz_cases::bad_files();
    assert!(files.len() >= 10, "tests/data/bad holds {} files", files.len());
    for file in &files {
        let outcome = fuzz_cases::run(&file.name, file.decoder, &file.bytes);
        // Links are read leniently (bad keys skipped); the one PNG whose
        // image part is valid decodes (tests/core/probe/input.rs); the rest are refused.
        let accepted = file.decoder == fuzz_cases::Decoder::Link || file.name == "png-inflate-bomb.png";
        let want = if accepted { fuzz_cases::Outcome::Accepted } else { fuzz_cases::Outcome::Refused };
        assert_eq!(outcome, Ok(want), "{}", file.name);
    }
    println!("{} files of tests/data/bad handled; {} MiB live now", files.len(), crate::ALLOCATOR.allocated() >> 20);
}

#[test]
fn the_cap_refuses_an_allocation_over_it() {
    // The child process aborts on the refused allocation: the parent checks it did.
    let test = crate::isolated::test_name(module_path!(), "the_cap_refuses_an_allocation_over_it");
    if crate::isolated::is_child(&test) {
        crate::ALLOCATOR.set_limit(CAP).expect("the test process holds less than the cap");
        let big: Vec<u8> = Vec::with_capacity(CAP + 1);
        println!("allocated {} bytes", big.capacity());
        return;
    }
    let exe = std::env::current_exe().expect("test binary");
    let out = std::process::Command::new(exe)
        .args(["--exact", &test, "--nocapture"])
        .env(crate::isolated::CHILD, &test)
        .output()
        .expect("run child");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "an allocation over the cap went through");
    assert!(stderr.contains("memory allocation of") && stderr.contains("failed"), "{stderr}");
}
