//! `shlab lessons`: list the lessons, or validate a folder of lesson files.

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Validate the lesson files in this folder instead of listing the built-in ones.
    #[arg(long)]
    check: Option<String>,
}

pub fn run(args: Args) -> Result<(), String> {
    let Args { check } = args;
    let lessons = match &check {
        Some(dir) => shlab::lesson::load_dir(std::path::Path::new(dir), &shlab::ui::figures::vocabulary()),
        None => shlab::lesson::embedded(&shlab::ui::figures::vocabulary()),
    };
    match lessons {
        Ok(lessons) => {
            for (i, l) in lessons.iter().enumerate() {
                println!("{:>2}  {:<24} {}", i + 1, l.id, l.title);
            }
            if let Some(dir) = check {
                eprintln!("{dir}: {} lesson(s), all valid", lessons.len());
            }
            Ok(())
        }
        Err(errors) => Err(errors.iter().map(|e| e.to_string()).collect::<Vec<_>>().join("\n")),
    }
}
