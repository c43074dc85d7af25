//! Memory bounded by design: under a global allocator that refuses to let
//! the process hold more than [`CAP`] (so no single allocation can be
//! larger), every file in tests/data/bad/ and headers claiming the largest
//! sizes are refused or read within the cap. A refused allocation aborts
//! the process, so a decoder that tries one fails this test. The allocator
//! is the `cap` crate's, which keeps `unsafe_code` forbidden here.
//!
//! The fuzz test (tests/fuzz.rs) runs every fuzz case under the same cap.

mod fuzz_cases;

#[global_allocator]
static ALLOCATOR: cap::Cap<std::alloc::System> = cap::Cap::new(std::alloc::System, CAP);

/// 1 GiB for everything the process holds, as exrs's allocation test caps it.
const CAP: usize = 1 << 30;

#[test]
fn every_bad_file_is_handled_within_the_cap() {
    let files = fuzz_cases::bad_files();
    assert!(files.len() >= 10, "tests/data/bad holds {} files", files.len());
    for file in &files {
        let outcome = fuzz_cases::run(&file.name, file.decoder, &file.bytes);
        // Links are read leniently (bad keys skipped); the one PNG whose
        // image part is valid decodes (probe_input.rs); the rest are refused.
        let accepted = file.decoder == fuzz_cases::Decoder::Link || file.name == "png-inflate-bomb.png";
        let want = if accepted { fuzz_cases::Outcome::Accepted } else { fuzz_cases::Outcome::Refused };
        assert_eq!(outcome, Ok(want), "{}", file.name);
    }
    println!("{} files of tests/data/bad handled; {} MiB live now", files.len(), ALLOCATOR.allocated() >> 20);
}

#[test]
fn the_cap_refuses_an_allocation_over_it() {
    // In a child process: a refused allocation aborts.
    if std::env::var_os("SHLAB_ALLOC_CAP_CHILD").is_some() {
        let big: Vec<u8> = Vec::with_capacity(CAP + 1);
        println!("allocated {} bytes", big.capacity());
        return;
    }
    let exe = std::env::current_exe().expect("test binary");
    let out = std::process::Command::new(exe)
        .args(["--exact", "the_cap_refuses_an_allocation_over_it", "--nocapture"])
        .env("SHLAB_ALLOC_CAP_CHILD", "1")
        .output()
        .expect("run child");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "an allocation over the cap went through");
    assert!(stderr.contains("memory allocation of") && stderr.contains("failed"), "{stderr}");
}
