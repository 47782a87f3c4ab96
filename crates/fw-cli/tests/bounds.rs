//! Regression tests of issue 16, sections 1–2, on the real binary: values
//! outside the documented physical ranges (docs/case.md, "Physical
//! ranges"), lattices too large for memory and runaway requests are bad
//! input — exit code 2 and one line naming the key — never a silent answer,
//! a panic, an allocation abort or a hang. Each case is a reproduction from
//! the issue.

use std::process::Command;

/// Runs `fw args`; returns (exit code, stderr).
fn fw(args: &[&str]) -> (i32, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_fw"))
        .args(args)
        .output()
        .expect("the fw binary runs");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn assert_bad_input(args: &[&str], key: &str) {
    let (code, err) = fw(args);
    assert_eq!(code, 2, "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{args:?}: one line, got {err}");
    assert!(
        err.starts_with(&format!("error: {key}: ")),
        "{args:?}: {err}"
    );
}

#[test]
fn silent_nonsense_is_refused() {
    for (args, key) in [
        (
            &["modes", "--set", "materials.lucite.youngs_modulus=1e-300"][..],
            "materials.lucite.youngs_modulus",
        ),
        (
            &[
                "sweep",
                "--set",
                "B.fold_angle=85",
                "--set",
                "C.fold_angle=-85",
            ],
            "components[2].fold_angle",
        ),
        (&["aero", "--alpha", "1e308"], "alpha"),
        (&["aero", "--alpha", "90"], "alpha"),
        (
            &["sweep", "--set", "modes.damping_ratio=0.5"],
            "modes.damping_ratio",
        ),
        // α = 1: a lattice root at z = 1, no divergence test (issue 16 §3);
        // refused by the stability analyses before any model is built.
        (
            &["sweep", "--set", "lattice.wake_relaxation=1"],
            "lattice.wake_relaxation",
        ),
        (
            &["study", "--vary", "lattice.wake_relaxation=0.98:1:0.02"],
            "lattice.wake_relaxation",
        ),
        (
            &["sweep", "--set", "modes.damping_ratio=0.99"],
            "modes.damping_ratio",
        ),
        (
            &["sweep", "--set", "B.hinge.stiffness=1e300"],
            "components[1].hinge.stiffness",
        ),
        (&["sweep", "--set", "flow.density=1e5"], "flow.density"),
        (&["sweep", "--speeds", "0.001:1:0.1"], "flow.speeds"),
        // The clamped first component has no hinge: named as such, not as
        // a missing key of the table the override would create.
        (
            &["sweep", "--set", "A.hinge.stiffness=1"],
            "components[0].hinge",
        ),
        // A plate beyond 200 x 200 elements: minutes of eigen-solve.
        (
            &["modes", "--set", "C.mesh=[400,400]"],
            "components[2].mesh",
        ),
    ] {
        assert_bad_input(args, key);
    }
}

#[test]
fn oversized_and_runaway_requests_are_refused() {
    for (args, key) in [
        (
            &["sweep", "--set", "B.wake_panels=100000"][..],
            "components[1].wake_panels",
        ),
        (
            &["sweep", "--set", "lattice.panel_length=1e-4"],
            "lattice.panel_length",
        ),
        (&["sweep", "--set", "B.strips=1000"], "components[1].strips"),
        // Issue 16 §4: the error names the case key, not the plate
        // stage's internal `components[0].n_elastic`.
        (&["modes", "--set", "A.mesh=[1,1]"], "modes.component_modes"),
        (
            &["sweep", "--set", "flow.speeds=[5.0,40.0,1e-9]"],
            "flow.speeds",
        ),
        (
            &["sweep", "--set", "modes.component_modes=500"],
            "modes.component_modes",
        ),
        (
            &["sweep", "--set", "A.support=free"],
            "components[0].support",
        ),
        (&["--threads", "100000", "sweep"], "--threads"),
    ] {
        assert_bad_input(args, key);
    }
}
