//! The lecture hall and the keyboard (issue 28), on the real app under an
//! egui_kittest harness, read through its AccessKit tree (the names a
//! screen reader reads; the native build sends the same tree to AT-SPI,
//! UI Automation or NSAccessibility through eframe's accesskit feature):
//! a student with a keyboard alone reaches and works the order slider, an
//! effect toggle and a lesson step; every control has an accessible name;
//! the focused control has a visible ring; PgUp/PgDn always move between
//! lessons, the arrows only when no control has focus; B blanks the
//! screen and brings it back.

use super::*;
use egui::Key;
use egui_kittest::kittest::{NodeT, Queryable};

/// The most Tab presses a control may be away (the whole window, every
/// control shown, is fewer than this many stops).
const MAX_TABS: usize = 200;

type AppHarness = egui_kittest::Harness<'static, ShLabApp>;

/// The real app at `size`, as the window draws it (no GPU device).
fn harness(start: AppStart, size: egui::Vec2, all_controls: bool) -> AppHarness {
    let (_, mut app) = super::app(start);
    app.prefs.all_controls = all_controls;
    let mut harness = egui_kittest::Harness::builder()
        .with_size(size)
        // Glyphs are not this test's subject (the lesson panel's ✓ and ᵀ,
        // which the app's fonts lack, are drawn as boxes: reported in issue 28's work).
        .allow_missing_glyphs()
        .with_context_setup(|ctx| ctx.set_fonts(app_fonts()))
        .build_ui_state(
            |ui, app: &mut ShLabApp| {
                let mut frame = eframe::Frame::_new_kittest();
                eframe::App::ui(app, ui, &mut frame);
            },
            app,
        );
    for _ in 0..SETTLE_FRAMES {
        harness.step();
    }
    harness
}

fn press(harness: &mut AppHarness, key: Key) {
    harness.key_press(key);
    harness.step();
}

/// The label of the node with keyboard focus, if any.
fn focused(harness: &AppHarness) -> Option<String> {
    harness.root().children_recursive().find(|n| n.is_focused()).map(|n| n.accesskit_node().label().unwrap_or_default())
}

/// Presses Tab until the control labelled `label` has focus; returns how many presses it took.
fn tab_to(harness: &mut AppHarness, label: &str) -> usize {
    for n in 1..=MAX_TABS {
        press(harness, Key::Tab);
        if focused(harness).as_deref() == Some(label) {
            return n;
        }
    }
    panic!("{label:?} is not reachable with Tab within {MAX_TABS} presses");
}

/// The rects of the focus rings drawn in the last frame.
fn rings(harness: &AppHarness) -> Vec<egui::Rect> {
    fn walk(shape: &egui::Shape, out: &mut Vec<egui::Rect>) {
        match shape {
            egui::Shape::Rect(r)
                if r.stroke.color == slides::FOCUS_RING && r.stroke.width == slides::FOCUS_RING_WIDTH =>
            {
                out.push(r.rect)
            }
            egui::Shape::Vec(shapes) => shapes.iter().for_each(|s| walk(s, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    for clipped in &harness.output().shapes {
        walk(&clipped.shape, &mut out);
    }
    out
}

#[test]
fn a_keyboard_alone_moves_the_order_toggles_an_effect_and_steps_the_lesson() {
    let mut h = harness(AppStart { lesson: Some("overview".into()), ..Default::default() }, TALL, true);
    assert_eq!(h.state().lesson_id(), Some("overview"), "the lessons loaded: {:?}", h.state().model.errors);
    assert_eq!(focused(&h), None, "nothing has focus at start");
    assert!(rings(&h).is_empty(), "no ring without focus");

    // The order slider: Tab to it, then the arrows move it.
    tab_to(&mut h, "order L");
    let ring = rings(&h);
    let slider = h.query_all_by_label("order L").find(|n| n.is_focused()).map(|n| n.rect()).expect("focused slider");
    assert!(
        ring.len() == 1 && ring[0].contains_rect(slider),
        "a ring around the focused slider: {ring:?} vs {slider:?}"
    );
    let order = h.state().model.scene().order;
    press(&mut h, Key::ArrowRight);
    assert_eq!(h.state().model.scene().order, order + 1, "Right raises the order by one");
    press(&mut h, Key::ArrowLeft);
    press(&mut h, Key::ArrowLeft);
    assert_eq!(h.state().model.scene().order, order - 1, "Left lowers it");
    assert_eq!(h.state().lesson_id(), Some("overview"), "the arrows moved the slider, not the lesson");

    // An effect toggle: Tab on to it, Space and Enter flip it.
    let effects = h.state().model.scene().effects;
    tab_to(&mut h, "diffuse");
    press(&mut h, Key::Space);
    let diffuse = |h: &AppHarness| h.state().model.scene().effects.contains(Effects::DIFFUSE);
    assert_eq!(diffuse(&h), !effects.contains(Effects::DIFFUSE), "Space toggles diffuse");
    press(&mut h, Key::Enter);
    assert_eq!(h.state().model.scene().effects, effects, "Enter toggles it back");

    // A lesson step: its button ("2": order 4), by Tab and Enter.
    tab_to(&mut h, "2");
    press(&mut h, Key::Enter);
    assert_eq!(h.state().model.scene().order, 4, "step 2 of the overview sets order 4");

    // PgDn moves on even with a control focused; Escape lets go of the
    // focus, and then the arrows move between lessons.
    let ids = h.state().lesson_ids();
    press(&mut h, Key::PageDown);
    assert_eq!(h.state().lesson_id(), Some(ids[1].as_str()), "PgDn with a control focused");
    press(&mut h, Key::PageUp);
    assert_eq!(h.state().lesson_id(), Some(ids[0].as_str()), "PgUp with a control focused");
    press(&mut h, Key::Escape);
    assert_eq!(focused(&h), None, "Escape clears the focus");
    press(&mut h, Key::ArrowRight);
    assert_eq!(h.state().lesson_id(), Some(ids[1].as_str()), "Right with nothing focused");
}

/// Every control a student can act on has a name a screen reader reads,
/// in the normal layout with every control shown, in each of these
/// lessons (their figures and steps), and in presenter mode; each figure
/// is named after itself.
#[test]
fn every_control_and_figure_has_an_accessible_name() {
    for lesson in ["overview", "radiance-and-irradiance", "hard-cases", "sh-lobes", "conventions"] {
        for presenter in [false, true] {
            let start = AppStart { lesson: Some(lesson.into()), ..Default::default() };
            let mut h = harness(start, if presenter { HD } else { TALL }, true);
            h.state_mut().lecture.set_presenter(presenter);
            for _ in 0..SETTLE_FRAMES {
                h.step();
            }
            let unnamed = h.unnamed_widgets();
            assert!(unnamed.is_empty(), "{lesson} (presenter {presenter}): unnamed controls:\n{}", unnamed.join("\n"));
            let inputs = h
                .root()
                .children_recursive()
                .filter(|n| egui::accessibility::is_input(n.accesskit_node().role()))
                .count();
            assert!(inputs >= if presenter { 3 } else { 30 }, "{lesson}: only {inputs} controls in the tree");
            if let Some(figure) = h.state().lecture.current().and_then(|l| l.figure) {
                let name = format!("figure: {}", figure.as_str().replace('-', " "));
                let node = h.get_by_label(&name);
                assert_eq!(node.accesskit_node().role(), egui::accesskit::Role::Figure, "{lesson}");
                assert!(
                    node.accesskit_node().description().is_some_and(|d| d.len() > 20),
                    "{lesson}: the figure's caption is its description"
                );
            }
        }
    }
}

#[test]
fn b_blanks_the_screen_and_brings_it_back() {
    let (ctx, mut app) = super::app(AppStart { lesson: Some("overview".into()), ..Default::default() });
    let shown = frame(&ctx, &mut app, Vec::new());
    assert!(shown.len() > 10, "the app draws text: {shown:?}");
    let blank = frame(&ctx, &mut app, key(egui::Key::B));
    assert!(app.slides.blank && blank.is_empty(), "B: nothing but black ({blank:?})");
    // Still blank on the next frame, and the lesson keys still work behind it.
    assert!(frame(&ctx, &mut app, key(egui::Key::PageDown)).is_empty());
    assert_ne!(app.lesson_id(), Some("overview"), "PgDn moved on behind the blank screen");
    let back = frame(&ctx, &mut app, key(egui::Key::B));
    assert!(!app.slides.blank && back.len() > 10, "B again brings it back");
    // With a control focused (Tab) B still blanks: only a text field takes the keys.
    frame(&ctx, &mut app, key(egui::Key::Tab));
    assert!(ctx.memory(|m| m.focused().is_some()), "Tab focused a control");
    frame(&ctx, &mut app, key(egui::Key::B));
    assert!(app.slides.blank, "B with a control focused");
    app.lecture.set_presenter(true);
    frame(&ctx, &mut app, key(egui::Key::Escape));
    assert!(!app.slides.blank, "Escape brings it back");
    assert!(app.lecture.presenter, "and does not also leave presenter mode");
}

#[test]
fn a_picture_is_named_after_the_lesson_and_the_order() {
    use slides::{Picture, file_name};
    assert_eq!(
        file_name(Some("hard-cases"), 2, Picture::Viewport, [1920, 1080]),
        "hard-cases-order2-viewport-1920x1080.png"
    );
    assert_eq!(file_name(None, 8, Picture::Figure, [800, 600]), "sh-lab-order8-figure-800x600.png");
    // P asks for one; without a GPU device the app says why instead.
    let (ctx, mut app) = super::app(AppStart { lesson: Some("hard-cases".into()), ..Default::default() });
    frame(&ctx, &mut app, key(egui::Key::P));
    assert!(!app.slides.busy(), "the request was taken");
    assert!(
        app.model
            .errors
            .iter()
            .any(|e| e.contains("cannot save the viewport as a picture") && e.contains("no GPU device")),
        "{:?}",
        app.model.errors
    );
    // The PNG encoder: an 2×1 image reads back as written.
    let png = slides::encode_png(&[255, 0, 0, 255, 0, 0, 255, 255], [2, 1]).expect("encodes");
    let image = image::load_from_memory(&png).expect("decodes").to_rgba8();
    assert_eq!(
        (image.width(), image.height(), image.as_raw().as_slice()),
        (2, 1, &[255, 0, 0, 255, 0, 0, 255, 255][..])
    );
}
