//! Lesson files: every one parses and validates, none is forgotten by the
//! embedded list, a broken one names file, line and field, and each
//! lesson's key holds exactly the effects it names.

use shlab::lesson::{self, EMBEDDED};
use shlab::scene::Effects;

#[test]
fn every_lesson_parses_and_validates() {
    let lessons = lesson::embedded()
        .unwrap_or_else(|errors| panic!("{}", errors.iter().map(|e| e.to_string()).collect::<Vec<_>>().join("\n")));
    assert_eq!(lessons.len(), EMBEDDED.len());
    for l in &lessons {
        assert!(!l.title.is_empty() && !l.slide.is_empty() && !l.text.trim().is_empty(), "{}", l.file);
    }
}

#[test]
fn the_embedded_list_is_the_lessons_folder() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("lessons");
    let mut on_disk: Vec<String> = std::fs::read_dir(&dir)
        .expect("lessons/")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".md"))
        .collect();
    on_disk.sort();
    let mut embedded: Vec<String> = EMBEDDED.iter().map(|(n, _)| n.to_string()).collect();
    embedded.sort();
    assert_eq!(on_disk, embedded, "add new lesson files to lesson::EMBEDDED");
    // And the folder loads the same lessons as the binary has.
    let from_disk = lesson::load_dir(&dir).expect("lessons/ loads");
    let built_in = lesson::embedded().expect("embedded lessons parse");
    assert_eq!(from_disk.iter().map(|l| &l.id).collect::<Vec<_>>(), built_in.iter().map(|l| &l.id).collect::<Vec<_>>());
}

#[test]
fn each_lessons_key_holds_only_the_effects_it_names() {
    for l in lesson::embedded().expect("lessons parse") {
        let named = Effects::parse(&l.scene.effects.join(",")).expect("names parse");
        assert_eq!(l.effects, named, "{}", l.file);
        for (e, name) in Effects::ALL {
            assert_eq!(l.effects.contains(*e), l.scene.effects.iter().any(|n| n == name), "{}: {name}", l.file);
        }
    }
}

fn error_of(text: &str) -> shlab::lesson::LessonError {
    match lesson::parse("broken.md", text, &lesson::probe_names()) {
        Ok(l) => panic!("{} parsed", l.id),
        Err(e) => e,
    }
}

#[test]
fn a_broken_lesson_names_file_line_and_field() {
    let good = "+++\nid = \"x\"\ntitle = \"X\"\nslide = \"S\"\n[scene]\neffects = [\"sh\"]\n+++\nText.\n";
    assert!(lesson::parse("good.md", good, &lesson::probe_names()).is_ok());

    let e = error_of(&good.replace("[\"sh\"]", "[\"sh\", \"glow\"]"));
    assert_eq!((e.file.as_str(), e.line), ("broken.md", 6), "{e}");
    assert!(e.message.contains("scene.effects") && e.message.contains("glow"), "{e}");

    let e = error_of(&good.replace("slide = \"S\"\n", "slide = \"S\"\ncolour = 3\n"));
    assert_eq!(e.line, 5, "unknown field on line 5: {e}");
    assert!(e.message.contains("colour"), "{e}");

    let e = error_of(&good.replace("[scene]\n", "[scene]\norder = 40\n"));
    assert!(e.to_string().starts_with("broken.md:6:") && e.message.contains("order"), "{e}");

    let e = error_of(&good.replace("[scene]\n", "[scene]\nprobe = \"mars.exr\"\n"));
    assert!(e.message.contains("mars.exr"), "{e}");

    let e = error_of(&good.replace("title = \"X\"\n", ""));
    assert!(e.message.contains("title"), "{e}");

    assert!(error_of("no front matter").message.contains("+++"));
    assert!(error_of("+++\nid = \"x\"\n").message.contains("closing"));
    assert!(error_of(&good.replace("Text.\n", "")).message.contains("no text"));

    let two = vec![("a.md".to_string(), good.to_string()), ("b.md".to_string(), good.to_string())];
    let errors = lesson::parse_all(&two, &lesson::probe_names()).expect_err("duplicate ids");
    assert!(errors[0].to_string().starts_with("b.md:2:") && errors[0].message.contains("a.md"), "{}", errors[0]);
}

#[test]
fn a_lesson_names_a_known_figure_and_sets_exactly_its_scene() {
    let good = "+++\nid = \"x\"\ntitle = \"X\"\nslide = \"S\"\nfigure = \"bands\"\n[scene]\neffects = [\"sh\"]\norder = 3\nspin = true\n+++\nText.\n";
    let l = lesson::parse("good.md", good, &lesson::probe_names()).expect("parses");
    assert_eq!((l.figure.as_deref(), l.scene.spin), (Some("bands"), true));
    let e = error_of(&good.replace("\"bands\"", "\"pie-chart\""));
    assert_eq!(e.line, 5, "{e}");
    assert!(e.message.contains("pie-chart") && e.message.contains("sh-gallery"), "{e}");
    let e = error_of(&good.replace("spin = true\n", "spin = true\nmaterial = { ka = 2.0 }\n"));
    assert!(e.message.contains("scene.material.ka") && e.line == 10, "{e}");
    // apply() replaces the effects (never merges them with what was on).
    let mut scene = shlab::scene::Scene { effects: Effects::REFLECTION | Effects::BUMP, ..Default::default() };
    let window = l.apply(&mut scene);
    assert_eq!((scene.effects, scene.order, window), (Effects::SH_IRRADIANCE, 3, shlab::sh::WindowKind::None));
    let with_material = good.replace("spin = true\n", "spin = true\nmaterial = { ka = 0.3, m = 100.0 }\n");
    let l = lesson::parse("m.md", &with_material, &lesson::probe_names()).expect("parses");
    l.apply(&mut scene);
    assert_eq!((scene.material.ka, scene.material.shininess), (0.3, 100.0));
    assert_eq!(scene.material.kd, shlab::scene::Material::default().kd, "unnamed values stay");
}

#[test]
fn every_slide_of_the_lecture_has_a_lesson() {
    // The slide titles of the lecture; the
    // "Video" slide has no content to teach.
    let slides = [
        "Real-time lighting",
        "Real-time illumination",
        "Reflection mapping",
        "Environment mapping",
        "Environment maps from light probes",
        "Bump-mapping",
        "Irradiance maps",
        "Precomputed Irradiance Map",
        "Problem with traditional irradiance maps",
        "Introduction to spherical harmonics",
        "Spherical Harmonics",
        "Representing incident radiance and irradiance",
        "For Lambertian surfaces",
        "9 parameter approximation",
        "Projecting illumination into spherical harmonic basis",
        "Weighted sums of pixels",
        "During rendering",
        "Results",
        "SH lighting in games",
    ];
    let lessons = lesson::embedded().expect("lessons parse");
    for s in slides {
        assert!(lessons.iter().any(|l| l.slide == s), "no lesson teaches the slide '{s}'");
    }
    let figures: std::collections::HashSet<_> = lessons.iter().filter_map(|l| l.figure.as_deref()).collect();
    for f in lesson::FIGURES {
        assert!(figures.contains(f), "no lesson shows the figure '{f}'");
    }
}
