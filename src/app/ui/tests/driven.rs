//! The panels as a student drives them: the controls panel's text stays
//! inside it, and the coefficient sliders, the channel choice and a
//! question work through real pointer and key events on the widgets' marks
//! (as the browser test drives them).

use super::*;

/// The controls panel at 1280×720 in every lesson (all controls shown):
/// every text starts and ends inside the panel, so no label, button or
/// menu runs under the viewport (where it was cut off).
#[test]
fn the_controls_panel_text_stays_inside_the_panel() {
    let mut failures = Vec::new();
    for all in [false, true] {
        for lesson in ["irradiance-maps", "sh-in-games", "conventions", "hard-cases", "overview"] {
            let (ctx, mut app) = app(AppStart { lesson: Some(lesson.into()), ..Default::default() });
            app.prefs.all_controls = all;
            let input = || egui::RawInput {
                screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, HD)),
                ..Default::default()
            };
            let mut output = None;
            for _ in 0..SETTLE_FRAMES {
                let mut frame = eframe::Frame::_new_kittest();
                output = Some(ctx.run_ui(input(), |ui| eframe::App::ui(&mut app, ui, &mut frame)));
            }
            let panel = app.layout().controls.expect("the desk layout has a controls panel");
            let mut texts = Vec::new();
            for clipped in &output.expect("drawn").shapes {
                collect_unclipped(&clipped.shape, &mut texts);
            }
            for (r, text) in texts {
                if text.starts_with(SQUEEZED) {
                    failures
                        .push(format!("{lesson} (all controls {all}): {text:?} is wrapped a letter or two per line"));
                }
                if r.min.x < panel.max.x - EDGE_SLACK && r.max.x > panel.max.x + EDGE_SLACK {
                    failures.push(format!(
                        "{lesson} (all controls {all}): {text:?} spans {:.0}..{:.0}, the panel ends at {:.0}",
                        r.min.x, r.max.x, panel.max.x
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Marks a text squeezed into a column of a letter or two per line.
const SQUEEZED: &str = "(squeezed) ";

/// Every text shape: where it is drawn, unclipped, and its text.
fn collect_unclipped(shape: &egui::Shape, out: &mut Vec<(egui::Rect, String)>) {
    match shape {
        egui::Shape::Text(t) if !t.galley.text().trim().is_empty() => {
            let rows = &t.galley.rows;
            let squeezed =
                rows.len() > 2 && rows.iter().all(|r| r.char_count_excluding_newline() <= egui::text::CharIndex(2));
            let text = t.galley.text().to_string();
            out.push((t.visual_bounding_rect(), if squeezed { format!("{SQUEEZED}{text}") } else { text }))
        }
        egui::Shape::Vec(shapes) => shapes.iter().for_each(|s| collect_unclipped(s, out)),
        _ => {}
    }
}

// ---- The real UI driven by its marks, as the browser test drives it ----

/// A press, a move in `steps` and a release of the primary button, one frame each.
fn drag(ctx: &egui::Context, app: &mut ShLabApp, from: egui::Pos2, to: egui::Pos2, steps: usize, size: egui::Vec2) {
    let button = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: Default::default(),
    };
    frame_of(ctx, app, vec![egui::Event::PointerMoved(from)], size);
    frame_of(ctx, app, vec![button(from, true)], size);
    for i in 1..=steps {
        let at = from + (to - from) * (i as f32 / steps as f32);
        frame_of(ctx, app, vec![egui::Event::PointerMoved(at)], size);
    }
    frame_of(ctx, app, vec![button(to, false)], size);
    frame_of(ctx, app, Vec::new(), size);
}

/// The centre of what `name` shows in the last frame (it must show).
fn shown_centre(name: &str) -> egui::Pos2 {
    let place =
        crate::ui::marks::place_of(name).unwrap_or_else(|| panic!("{name} not drawn: {:?}", crate::ui::marks::names()));
    place.visible.unwrap_or_else(|| panic!("{name} is scrolled out of sight: {place:?}")).center()
}

/// On the during-rendering lesson (Grace Cathedral's table): clicking the
/// channel choice "G" and dragging the L_0,0 slider's rail moves the green
/// coefficient alone; dragging L_1,0 on "all" scales its colour; the reset
/// button restores the table. The marks the browser test uses are where
/// the widgets are.
#[test]
fn the_coefficient_sliders_edit_one_channel_or_all_through_the_panel() {
    // A drag that ends 40 points along a 100-point rail leaves the value a
    // good fraction of its ±2·L_00 range away; this is far above round-off.
    const MOVED: f64 = 0.05;
    let (ctx, mut app) = settled("during-rendering", false, TALL);
    let before = app.model.probe().radiance.clone();
    let click = |app: &mut ShLabApp, at: egui::Pos2| drag(&ctx, app, at, at, 0, TALL);
    click(&mut app, shown_centre("channel G"));
    let rail = shown_centre("coefficient L_0,0");
    drag(&ctx, &mut app, rail, rail + egui::vec2(40.0, 0.0), 4, TALL);
    let after = app.model.probe().radiance.clone();
    // Pressing on the rail sets the value under the pointer, so the new
    // value depends on the layout; that it moved, and on G alone, does not.
    assert!((after[0][1] - before[0][1]).abs() > MOVED, "G of L_0,0 moved: {:?} → {:?}", before[0], after[0]);
    assert_eq!((after[0][0], after[0][2]), (before[0][0], before[0][2]), "R and B of L_0,0 stay");
    assert_eq!(&after[1..], &before[1..], "the other coefficients stay");
    click(&mut app, shown_centre("channel all"));
    let rail = shown_centre("coefficient L_1,0");
    drag(&ctx, &mut app, rail, rail + egui::vec2(40.0, 0.0), 4, TALL);
    let all = app.model.probe().radiance.clone();
    let ratio = all[2][0] / before[2][0];
    assert!((ratio - 1.0).abs() > MOVED, "L_1,0 moved: {:?} → {:?}", before[2], all[2]);
    for ch in 0..3 {
        assert!((all[2][ch] - ratio * before[2][ch]).abs() < 1e-9, "colour kept: {:?} → {:?}", before[2], all[2]);
    }
    click(&mut app, shown_centre("reset coefficients"));
    assert_eq!(app.model.probe().radiance, before, "reset restores every channel");
}

/// A question of the lambertian-low-pass lesson (Â_4, which docs/errata.md gives as
/// −π/24 ≈ −0.1309): typing into its field and pressing Enter shows the
/// app's verdict, "right" for −0.13 and "not quite" for 5.
#[test]
fn a_question_answered_with_enter_shows_the_verdict() {
    // Taller than TALL: the lesson's steps, their live checks and the
    // figure come before its question in the column.
    const TALL: egui::Vec2 = egui::vec2(1280.0, 8000.0);
    let (ctx, mut app) = settled("lambertian-low-pass", false, TALL);
    let answer = |app: &mut ShLabApp, typed: &str| {
        let at = shown_centre("question 1");
        drag(&ctx, app, at, at, 0, TALL);
        let select_all = egui::Event::Key {
            key: egui::Key::A,
            physical_key: None,
            pressed: true,
            repeat: false,
            modifiers: egui::Modifiers::COMMAND,
        };
        frame_of(&ctx, app, vec![select_all, egui::Event::Text(typed.to_string())], TALL);
        frame_of(&ctx, app, key(egui::Key::Enter), TALL);
        frame_of(&ctx, app, Vec::new(), TALL);
        crate::ui::marks::text_of("question 1 verdict").unwrap_or_default()
    };
    let right = answer(&mut app, "-0.13");
    assert!(right.starts_with("right: a_hat_4 is -0.1309"), "{right}");
    let wrong = answer(&mut app, "5");
    assert!(wrong.starts_with("not quite"), "{wrong}");
    assert_eq!(app.lesson_id(), Some("lambertian-low-pass"), "typing moved no lesson");
}

/// The layouts figure's direction labels (fwd, back, left, right, up,
/// down) never touch one another, in the 256×256 slide render and in the
/// app's figure rect, on the small cross too (whose faces sit closer than
/// two labels are wide).
#[test]
fn the_layout_labels_do_not_touch() {
    const LABELS: [&str; 6] = ["fwd", "back", "left", "right", "up", "down"];
    let model = model_of(shlab_core::model::ProbeState::new(shlab_core::assets::default_probe()));
    let (_, app) = settled("light-probes", false, HD);
    let in_app = app.layout().figure.expect("light-probes has a figure").size();
    for size in [egui::vec2(256.0, 256.0), in_app] {
        let (_, mut app) = super::tests::app(AppStart::default());
        let ctx = egui::Context::default();
        style::apply(&ctx, true, false);
        let mut shapes = Vec::new();
        for _ in 0..3 {
            let input = egui::RawInput {
                screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, size)),
                ..Default::default()
            };
            let output = ctx.run_ui(input, |ui| {
                egui::CentralPanel::no_frame().show(ui, |ui| app.lecture.figure_by_id_ui("layouts", ui, &model));
            });
            shapes = output.shapes;
        }
        let mut texts = Vec::new();
        for clipped in &shapes {
            collect_text_rects(&clipped.shape, &mut texts);
        }
        let labels: Vec<(egui::Rect, String)> =
            texts.into_iter().filter(|(_, t)| LABELS.contains(&t.as_str())).collect();
        // Each label is drawn twice (its shadow 1 point off): 6 per layout, 3 layouts.
        assert_eq!(labels.len(), 2 * 6 * 3, "at {size:?}: {labels:?}");
        for (i, (a, la)) in labels.iter().enumerate() {
            for (b, lb) in &labels[i + 1..] {
                // A label and its own shadow overlap; two labels must not.
                let same = la == lb && (a.min - b.min).length() < 2.0;
                assert!(same || !a.intersects(*b), "at {size:?}: '{la}' at {a:?} touches '{lb}' at {b:?}");
            }
        }
    }
}
