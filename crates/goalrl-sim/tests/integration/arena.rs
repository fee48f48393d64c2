//! Tests of `goalrl_sim::arena` (`crates/goalrl-sim/src/arena.rs`).

use goalrl_sim::arena::*;
use goalrl_sim::geometry::Vec2;

#[test]
fn every_preset_compiles() {
    for (name, _) in PRESETS {
        let a = Arena::preset(name).unwrap();
        assert_eq!(a.name, name);
    }
}

/// A 5 m square with `n` small cylinders in a grid away from the start.
pub(crate) fn with_cylinders(n: usize) -> String {
    let mut t = String::from("name = 'many'\n[[rectangle]]\nmin = [0, 0]\nmax = [5, 5]\n[start]\nx = 0.2\ny = 0.2\n");
    for i in 0..n {
        let (x, y) = (1.0 + (i % 32) as f64 * 0.12, 1.0 + (i / 32) as f64 * 0.12);
        t.push_str(&format!("[[cylinder]]\ncenter = [{x:.2}, {y:.2}]\nradius = 0.01\n"));
    }
    t
}

#[test]
fn shapes_are_bounded() {
    assert_eq!(Arena::preset("maze").unwrap().shapes(), PAPER_MAZE_SHAPES);
    let at = |n: usize| {
        ArenaSpec::from_toml(&with_cylinders(n), "many.toml")
            .unwrap()
            .compile("many.toml", 0.037)
    };
    // The rectangle's 4 sides and the cylinders: at the limit, accepted; one more, refused.
    assert_eq!(at(MAX_SHAPES - 4).unwrap().shapes(), MAX_SHAPES);
    let e = at(MAX_SHAPES - 3).unwrap_err().to_string();
    assert!(
        e.contains("many.toml") && e.contains("201 shapes") && e.contains("at most 200"),
        "{e}"
    );
}

#[test]
fn unknown_preset_lists_the_known_ones() {
    let e = Arena::preset("moon").unwrap_err().to_string();
    assert!(e.contains("moon") && e.contains("open-5m"), "{e}");
    assert!(!e.contains("did you mean"), "nothing is close to `moon`: {e}");
    // A misspelt preset names the one it misspells, whoever called the loader.
    let e = Arena::load("open5m", 0.037).unwrap_err().to_string();
    assert!(e.contains("unknown arena `open5m`: did you mean `open-5m`?"), "{e}");
}

#[test]
fn malformed_files_name_the_field_and_the_fix() {
    let t = "name = 'x'\n[[rectangle]]\nmin = [0, 0]\nmax = [1, 1]\n[[cylinder]]\ncenter = [0.5, 0.5]\nradius = -1\n[start]\nx = 0.2\ny = 0.2\n";
    let e = ArenaSpec::from_toml(t, "bad.toml")
        .unwrap()
        .compile("bad.toml", 0.037)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bad.toml") && e.contains("cylinder[0].radius") && e.contains("positive"),
        "{e}"
    );

    let t = "name = 'x'\n[[rectangle]]\nmin = [0, 0]\nmax = [1, 1]\n[start]\nx = 0.01\ny = 0.5\n";
    let e = ArenaSpec::from_toml(t, "f.toml")
        .unwrap()
        .compile("f.toml", 0.037)
        .unwrap_err()
        .to_string();
    assert!(e.contains("start") && e.contains("overlaps"), "{e}");

    let t = "name = 'x'\n[[wall]]\npoints = [[0, 0], [1, 0]]\n[start]\nx = 0.5\ny = 0.5\n";
    let e = ArenaSpec::from_toml(t, "f.toml")
        .unwrap()
        .compile("f.toml", 0.037)
        .unwrap_err()
        .to_string();
    assert!(e.contains("open"), "{e}");

    let t = "name = 'x'\n[[rectangle]]\nmin = [0, 0]\nmax = [1, 1]\nsize = 3\n[start]\nx = 0.5\ny = 0.5\n";
    let e = ArenaSpec::from_toml(t, "f.toml").unwrap_err().to_string();
    assert!(e.contains("f.toml") && e.contains("size"), "{e}");
}

#[test]
fn absurd_sizes_and_unprintable_names_are_refused_as_such() {
    let t = "name = 'x'\n[[rectangle]]\nmin = [-1e308, -1e308]\nmax = [1e308, 1e308]\n[start]\nx = 0\ny = 0\n";
    let e = ArenaSpec::from_toml(t, "huge.toml")
        .unwrap()
        .compile("huge.toml", 0.037)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("rectangle[0]") && e.contains("±1000 m") && !e.contains("open"),
        "{e}"
    );
    let t = "name = 'x'\n[[rectangle]]\nmin = [0, 0]\nmax = [1, 1]\n[[cylinder]]\ncenter = [0.5, 0.5]\nradius = 1e9\n[start]\nx = 0.2\ny = 0.2\n";
    let e = ArenaSpec::from_toml(t, "f.toml")
        .unwrap()
        .compile("f.toml", 0.037)
        .unwrap_err()
        .to_string();
    assert!(e.contains("cylinder[0].radius") && e.contains("2000"), "{e}");
    let t = "name = \"a\\u0001b\"\n[[rectangle]]\nmin = [0, 0]\nmax = [1, 1]\n[start]\nx = 0.5\ny = 0.5\n";
    let e = ArenaSpec::from_toml(t, "f.toml")
        .unwrap()
        .compile("f.toml", 0.037)
        .unwrap_err()
        .to_string();
    assert!(e.contains("field `name`") && e.contains("control character"), "{e}");
}

#[test]
fn each_shape_kind_keeps_its_messages() {
    // The messages of the checks, verbatim, one case per check of each shape kind (and the
    // first of several errors wins: the rectangle before the cylinder before the start).
    let cases = [
        ("name = 'x'\n[[rectangle]]\nmin = [1, 1]\nmax = [0, 0]\n[start]\nx = 0.5\ny = 0.5\n", "f.toml: field `rectangle[0].max` must be greater than min on both axes; fix: swap min and max or fix the corner coordinates"),
        ("name = 'x'\n[[rectangle]]\nmin = [0, 0]\nmax = [1, 1]\n[[wall]]\npoints = [[0,0]]\n[start]\nx = 0.5\ny = 0.5\n", "f.toml: field `wall[0].points` has 1 point(s); fix: give at least two points, e.g. points = [[0, 0], [1, 0]]"),
        ("name = 'x'\n[[rectangle]]\nmin = [0, 0]\nmax = [1, 1]\n[[wall]]\npoints = [[0,0],[5000,1]]\n[start]\nx = 0.5\ny = 0.5\n", "f.toml: field `wall[0].points` is 5e3 m, beyond the ±1000 m an arena may span; fix: give coordinates in metres within ±1000 (the e-puck is 7 cm across)"),
        ("name = 'x'\n[[enclosure]]\ncenter = [0.5, 0.5]\nradius = -2\n[start]\nx = 0.5\ny = 0.5\n", "f.toml: field `enclosure[0].radius` must be > 0, got -2; fix: give a positive size in metres"),
        ("name = 'x'\n[[rectangle]]\nmin = [0, 0]\nmax = [1, 1]\n[[cylinder]]\ncenter = [0.2, 0.2]\nradius = 3000\n[start]\nx = 0.5\ny = 0.5\n", "f.toml: field `cylinder[0].radius` is 3e3 m, beyond the 2000 m an arena may span; fix: give a size in metres of at most 2000"),
        ("name = 'x'\n[[rectangle]]\nmin = [0, 0]\nmax = [1, 1]\n[[box]]\ncenter = [0.2, 0.2]\nsize = [0.1, 0.1]\nangle_deg = inf\n[start]\nx = 0.5\ny = 0.5\n", "f.toml: field `box[0].angle_deg` is not a finite number; fix: write a finite number of degrees (no nan or inf)"),
        ("name = 'x'\n[[rectangle]]\nmin = [0, 0]\nmax = [1, 1]\n[[box]]\ncenter = [0.2, 0.2]\nsize = [0, 0.1]\n[start]\nx = 0.5\ny = 0.5\n", "f.toml: field `box[0].size[0]` must be > 0, got 0; fix: give a positive size in metres"),
        ("name = 'x'\n[[rectangle]]\nmin = [0, 0]\nmax = [1, 1]\n[[track]]\npoints = [[0.1,0.1]]\nwidth = 0.1\n[start]\nx = 0.5\ny = 0.5\n", "f.toml: field `track[0].points` has 1 point(s); fix: give at least two points"),
        ("name = 'x'\n[[rectangle]]\nmin = [0, 0]\nmax = [1, 1]\n[[track]]\npoints = [[0.1,0.1],[0.2,0]]\nwidth = 0\n[start]\nx = 0.5\ny = 0.5\n", "f.toml: field `track[0].width` must be > 0, got 0; fix: give a positive size in metres"),
        ("name = 'x'\n[[rectangle]]\nmin = [0, 0]\nmax = [1, 1]\n[[ring]]\ncenter = [0, 0]\nradius = -0.1\nwidth = 0.1\n[start]\nx = 0.5\ny = 0.5\n", "f.toml: field `ring[0].radius` must be > 0, got -0.1; fix: give a positive size in metres"),
        ("name = 'x'\n[[rectangle]]\nmin = [0, 0]\nmax = [1, 1]\n[start]\nx = nan\ny = 0.5\n", "f.toml: field `start` is not a finite number; fix: write a finite number of metres (no nan or inf)"),
        ("name = 'x'\n[[rectangle]]\nmin = [0, 0]\nmax = [1, 1]\n[start]\nx = 0.5\ny = 0.5\ntheta_deg = inf\n", "f.toml: field `start.theta_deg` is not a finite number; fix: write a finite number of degrees (no nan or inf)"),
        ("name = 'x'\n[[cylinder]]\ncenter = [0.2, 0.2]\nradius = 0.1\n[start]\nx = 0.5\ny = 0.5\n", "f.toml: field `rectangle` the arena has no walls; fix: add a [[rectangle]] outline, an [[enclosure]] or [[wall]] polylines around the start"),
        ("name = 'x'\n[[rectangle]]\nmin = [0, 0]\nmax = [1, 1]\n[start]\nx = 0.01\ny = 0.5\n", "f.toml: field `start` the robot (radius 0.037 m) at (0.01, 0.5) overlaps a wall or obstacle (clearance 0.0100 m); fix: move the start pose into free space"),
        ("name = 'x'\n[[wall]]\npoints = [[0, 0], [1, 0]]\n[start]\nx = 0.5\ny = 0.5\n", "f.toml: field `start` the arena is open: a ray from the start at 0° escapes; fix: close the walls around the start pose (e.g. with a [[rectangle]])"),
        ("name = 'x'\n[[rectangle]]\nmin = [1, 1]\nmax = [0, 0]\n[[cylinder]]\ncenter = [0.2, 0.2]\nradius = 0\n[start]\nx = nan\ny = 0.5\n", "f.toml: field `rectangle[0].max` must be greater than min on both axes; fix: swap min and max or fix the corner coordinates"),
        ("name = ' '\n[[rectangle]]\nmin = [0, 0]\nmax = [1, 1]\n[start]\nx = 0.5\ny = 0.5\n", "f.toml: field `name` is empty; fix: give the arena a name"),
    ];
    for (text, want) in cases {
        let e = ArenaSpec::from_toml(text, "f.toml")
            .unwrap()
            .compile("f.toml", 0.037)
            .unwrap_err()
            .to_string();
        assert_eq!(e, want);
    }
}

#[test]
fn a_huge_garbage_line_gives_a_short_message() {
    let t = format!("name = 'x'\n{}\n", "@".repeat(5_000_000));
    let e = ArenaSpec::from_toml(&t, "garbage.toml").unwrap_err().to_string();
    assert!(e.contains("garbage.toml") && e.len() < 4_000, "{} bytes", e.len());
}

#[test]
fn tracks_are_dark_where_drawn() {
    let a = Arena::preset("circular-track").unwrap();
    let Track::Ring { center, radius, .. } = &a.tracks[0] else {
        panic!("expected a ring");
    };
    assert!(a.is_dark(*center + Vec2::new(*radius, 0.0)));
    assert!(!a.is_dark(*center));
}
