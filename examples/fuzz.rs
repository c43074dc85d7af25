//! The long fuzz run: `cargo run --release -p shlab --example fuzz -- N [DECODER] [FIRST]`
//! runs N mutated cases per decoder (exr, hdr, png, jpeg, lesson, link; all
//! when none is named), from case number FIRST (default 0), through the same
//! entries and rules as tests/app/input/fuzz.rs, under the same 1 GiB allocation cap.
//! A case that breaks a rule is written to target/fuzz-failures/ (turn it
//! into a file in tests/data/bad/ with a regression test); a case that
//! aborts the process is kept with SHLAB_FUZZ_TRACE=1 (see below).

/// The repository's root (this example belongs to src/app).
macro_rules! repo {
    () => {
        concat!(env!("CARGO_MANIFEST_DIR"), "/../..")
    };
}

#[path = "../tests/support/fuzz_cases/mod.rs"]
mod fuzz_cases;

use fuzz_cases::{DECODERS, Outcome};

#[global_allocator]
static ALLOCATOR: cap::Cap<std::alloc::System> = cap::Cap::new(std::alloc::System, usize::MAX);

/// As in tests/app/input/fuzz.rs.
const CASE_ALLOCATION_CAP: usize = 1 << 30;
/// Progress lines per decoder.
const PROGRESS_EVERY: u64 = 100_000;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let cases: u64 = args.first().and_then(|a| a.parse().ok()).unwrap_or(100_000);
    let only = args.get(1).map(|a| fuzz_cases::Decoder::from_name(a).unwrap_or_else(|| panic!("unknown decoder {a}")));
    let first: u64 = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(0);
    let seeds = fuzz_cases::seeds();
    let out = std::path::Path::new(repo!()).join("target/fuzz-failures");
    // SHLAB_FUZZ_TRACE=1 writes each case to target/fuzz-failures/current.bin
    // before running it: what was running when the process aborted.
    let trace = std::env::var_os("SHLAB_FUZZ_TRACE").is_some();
    std::panic::set_hook(Box::new(|_| {}));
    println!("decoder  cases  accepted  refused  failed  seconds  cases/s");
    for decoder in DECODERS.into_iter().filter(|d| only.is_none_or(|o| o == *d)) {
        let timer = std::time::Instant::now();
        let (mut accepted, mut refused, mut failed) = (0u64, 0u64, 0u64);
        for n in first..first + cases {
            let (index, bytes) = fuzz_cases::case(&seeds, Some(decoder), n);
            let seed = &seeds[index];
            if trace {
                std::fs::create_dir_all(&out).expect("target/fuzz-failures");
                std::fs::write(out.join("current"), format!("{} {n} {}", decoder.name(), seed.name)).expect("trace");
                std::fs::write(out.join("current.bin"), &bytes).expect("trace");
            }
            ALLOCATOR.set_limit(ALLOCATOR.allocated().saturating_add(CASE_ALLOCATION_CAP)).expect("limit");
            let outcome = fuzz_cases::run(&seed.name, seed.decoder, &bytes);
            ALLOCATOR.set_limit(usize::MAX).expect("no limit");
            match outcome {
                Ok(Outcome::Accepted) => accepted += 1,
                Ok(Outcome::Refused) => refused += 1,
                Err(message) => {
                    failed += 1;
                    eprintln!("{} case {n}: {message}", decoder.name());
                    std::fs::create_dir_all(&out).expect("target/fuzz-failures");
                    std::fs::write(out.join(format!("{}-{n}-{}", decoder.name(), seed.name)), &bytes).expect("write");
                }
            }
            if (n + 1 - first).is_multiple_of(PROGRESS_EVERY) {
                eprintln!("{}: {} cases done ({:.0} s)", decoder.name(), n + 1 - first, timer.elapsed().as_secs_f64());
            }
        }
        let seconds = timer.elapsed().as_secs_f64();
        println!(
            "{:7} {cases:7} {accepted:9} {refused:8} {failed:7} {seconds:8.1} {:8.0}",
            decoder.name(),
            cases as f64 / seconds.max(1e-9)
        );
    }
}
