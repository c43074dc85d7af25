//! Mutation fuzzing of every input path, on stable Rust, in the test suite.
//!
//! Valid files of every kind the app reads (tests/support/fuzz_cases/mod.rs: 121
//! OpenEXR files covering each compression, half and float, RGB, RGBA and
//! Y, scan lines, tiles and mip levels; Radiance RLE and flat; PNG 8 and 16
//! bit; JPEG; lesson files; a deep link) are mutated case by case and fed
//! through the entries the app uses (`lab::decode` then the projection of
//! its load job, `lesson::parse` then `Lesson::apply`, `AppStart::from_hash`).
//! A case passes when nothing panics or aborts, every error starts with the
//! file's name, and the case's live allocations grow by at most
//! [`CASE_ALLOCATION_CAP`] (a counting global allocator refuses more, which
//! aborts the test: so no single allocation exceeds it either).
//!
//! The fast tier runs [`FAST_CASES`], the heavy tier [`HEAVY_CASES`]
//! (`SHLAB_FUZZ_CASES=N` sets its count); `cargo run --release -p
//! shlab --example fuzz -- N` runs N per decoder. The runs set the
//! process's allocation limit and panic hook, so each runs in a process of
//! its own (`isolated`).

use crate::fuzz_cases;

use crate::isolated::isolated;
use fuzz_cases::{DECODERS, Decoder, Outcome};
use std::collections::BTreeMap;

/// Cases in the heavy tier: 10,000 per decoder, about 20 s in release on 2
/// shared cores (20,000 took 5.4 s).
const HEAVY_CASES: u64 = 60_000;
/// Cases in the fast tier: 500 per decoder, a smoke run of the same rules.
const FAST_CASES: u64 = 3_000;
/// Live-allocation growth one case may make: 1 GiB, as exrs's allocation
/// test caps it. The largest accepted probe needs about half (docs/robustness.md).
const CASE_ALLOCATION_CAP: usize = 1 << 30;
/// Failures listed in the assertion message.
const SHOWN_FAILURES: usize = 20;

#[test]
fn every_seed_is_a_valid_file_of_its_kind() {
    let seeds = fuzz_cases::seeds();
    for seed in &seeds {
        assert_eq!(fuzz_cases::run(&seed.name, seed.decoder, &seed.bytes), Ok(Outcome::Accepted), "{}", seed.name);
    }
    for d in DECODERS {
        assert!(seeds.iter().any(|s| s.decoder == d), "no seed for {}", d.name());
    }
    // Each EXR seed is stored the way its name says.
    use exr::prelude::Compression as C;
    let mut compressions = std::collections::BTreeSet::new();
    for seed in seeds.iter().filter(|s| s.decoder == Decoder::Exr) {
        let meta = exr::meta::MetaData::read_from_buffered(std::io::Cursor::new(&seed.bytes), true).expect("meta");
        let header = &meta.headers[0];
        let name = match header.compression {
            C::Uncompressed => "none",
            C::RLE => "rle",
            C::ZIP1 => "zips",
            C::ZIP16 => "zip",
            C::PIZ => "piz",
            C::PXR24 => "pxr24",
            C::B44 => "b44",
            C::B44A => "b44a",
            C::DWAA(_) => "dwaa",
            C::DWAB(_) => "dwab",
            _ => "other",
        };
        assert!(seed.name.starts_with(&format!("seed-{name}-")), "{} is stored as {name}", seed.name);
        let tiled = matches!(header.blocks, exr::meta::BlockDescription::Tiles(_));
        assert_eq!(tiled, !seed.name.ends_with("-lines.exr"), "{}", seed.name);
        compressions.insert(name);
    }
    assert_eq!(compressions.len(), 10, "{compressions:?}");
}

#[test]
fn a_few_mutated_inputs_never_panic_and_every_error_names_the_file() {
    isolated(module_path!(), "a_few_mutated_inputs_never_panic_and_every_error_names_the_file", || fuzz(FAST_CASES));
}

#[test]
#[ignore = "heavy: 60,000 fuzz cases, about 30 s on 2 cores"]
fn mutated_inputs_never_panic_and_every_error_names_the_file() {
    isolated(module_path!(), "mutated_inputs_never_panic_and_every_error_names_the_file", || {
        fuzz(std::env::var("SHLAB_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(HEAVY_CASES))
    });
}

/// Runs `cases` mutated cases and checks the rules of the module doc.
fn fuzz(cases: u64) {
    let seeds = fuzz_cases::seeds();
    let timer = std::time::Instant::now();
    let hook = std::panic::take_hook();
    // Panics are caught and reported per case; keep stderr readable.
    std::panic::set_hook(Box::new(|_| {}));
    let mut counts: BTreeMap<Decoder, [u64; 3]> = BTreeMap::new();
    let mut failures = Vec::new();
    for n in 0..cases {
        let (index, bytes) = fuzz_cases::case(&seeds, None, n);
        let seed = &seeds[index];
        crate::ALLOCATOR
            .set_limit(crate::ALLOCATOR.allocated().saturating_add(CASE_ALLOCATION_CAP))
            .expect("limit above use");
        let outcome = fuzz_cases::run(&seed.name, seed.decoder, &bytes);
        crate::ALLOCATOR.set_limit(usize::MAX).expect("no limit");
        let count = counts.entry(seed.decoder).or_default();
        match outcome {
            Ok(Outcome::Accepted) => count[0] += 1,
            Ok(Outcome::Refused) => count[1] += 1,
            Err(message) => {
                count[2] += 1;
                failures.push(format!("case {n}: {message}"));
            }
        }
    }
    std::panic::set_hook(hook);
    let seconds = timer.elapsed().as_secs_f64();
    println!("fuzz: {cases} cases over {} seeds in {seconds:.1} s", seeds.len());
    for (decoder, [accepted, refused, failed]) in &counts {
        println!(
            "  {:7} {:6} cases: {accepted} accepted, {refused} refused, {failed} failed",
            decoder.name(),
            accepted + refused + failed
        );
    }
    assert!(
        failures.is_empty(),
        "{} of {cases} cases broke the rules (reproduce with fuzz_cases::case(.., None, n)):\n{}",
        failures.len(),
        failures.iter().take(SHOWN_FAILURES).cloned().collect::<Vec<_>>().join("\n")
    );
    assert_eq!(counts.len(), DECODERS.len(), "every decoder got cases");
}
