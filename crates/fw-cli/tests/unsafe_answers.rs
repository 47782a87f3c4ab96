//! Regression tests of issue 16, section 1 (unsafe answers), on the real
//! binary, with the reproductions:
//! - a system already unstable at the first speed of a sweep is reported as
//!   "unstable below the sweep range" with its branches, never as a later
//!   crossing: `--speeds 15:40:0.25` (branch 2 unstable from 11.35 m/s), a
//!   dense fluid (`flow.density = 1e3`), a hinge without stiffness
//!   (divergent at the first speed) and a fold-angle study across the angle
//!   where the first speed turns unstable;
//! - an unstable flutter branch turning real is not a divergence
//!   (`C.fold_angle = 60`);
//! - near-rigid hinges converge to the rigid limit instead of creating
//!   zero-frequency "mechanisms" (`B.hinge.stiffness = 1e9`, `1e10`).

use std::process::{Command, Output};

use serde_json::Value;

fn fw_json(args: &[&str]) -> Value {
    let o: Output = Command::new(env!("CARGO_BIN_EXE_fw"))
        .args(args)
        .arg("--json")
        .output()
        .expect("the fw binary runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("one JSON document")
}

#[test]
fn a_branch_unstable_at_the_first_speed_is_the_critical_point() {
    let d = fw_json(&["sweep", "--speeds", "15:40:0.25"]);
    let c = &d["critical"];
    assert_eq!(c["kind"], "unstable_below_range", "{c}");
    assert_eq!(c["speed"], 15.0);
    let branches: Vec<u64> = c["branches"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b.as_u64().unwrap())
        .collect();
    assert!(branches.contains(&1), "branch 2 (0-based 1): {branches:?}");
    // The later onset (21.19 m/s) is still listed, but it is not critical.
    assert!(
        d["flutter"]
            .as_array()
            .unwrap()
            .iter()
            .any(|f| f["kind"] == "onset" && f["speed"].as_f64().unwrap() > 20.0)
    );
}

#[test]
fn a_dense_fluid_unstable_everywhere_is_not_stable() {
    let d = fw_json(&["sweep", "--set", "flow.density=1e3"]);
    assert_eq!(
        d["critical"]["kind"], "unstable_below_range",
        "{}",
        d["critical"]
    );
}

#[test]
fn divergence_at_the_first_speed_is_below_the_range() {
    let d = fw_json(&["sweep", "--set", "B.hinge.stiffness=0"]);
    assert_eq!(d["divergence"]["below_range"], true, "{}", d["divergence"]);
    assert_eq!(d["critical"]["kind"], "unstable_below_range");
    assert_eq!(d["critical"]["speed"], d["speeds"][0]);
}

#[test]
fn a_study_never_reports_a_later_crossing_as_critical() {
    let d = fw_json(&["study", "--vary", "B.fold_angle=84:88:1"]);
    let crit = d["critical"].as_array().unwrap();
    let kinds: Vec<&str> = crit.iter().map(|c| c["kind"].as_str().unwrap()).collect();
    assert!(kinds[..3].iter().all(|k| *k == "flutter"), "{kinds:?}");
    assert!(
        kinds[3..].iter().all(|k| *k == "unstable_below_range"),
        "{kinds:?}"
    );
    // The critical speed never rises past the first speed once unstable there.
    for c in &crit[3..] {
        assert_eq!(c["speed"], 5.0);
    }
}

#[test]
fn an_unstable_branch_turning_real_is_not_a_divergence() {
    let d = fw_json(&["sweep", "--set", "C.fold_angle=60"]);
    assert!(d["divergence"].is_null(), "{}", d["divergence"]);
    assert_eq!(d["critical"]["kind"], "flutter", "{}", d["critical"]);
    // The static divergence, a real root crossing z = 1, lies near 112 m/s.
    let d = fw_json(&["sweep", "--set", "C.fold_angle=60", "--speeds", "100:125:1"]);
    let u = d["divergence"]["speed"].as_f64().expect("a divergence");
    assert!((112.0..113.5).contains(&u), "divergence at {u} m/s");
    assert_ne!(d["divergence"]["below_range"], true);
}

#[test]
fn near_rigid_hinges_give_the_rigid_limit() {
    let critical = |k: &str| {
        let d = fw_json(&["sweep", "--set", &format!("B.hinge.stiffness={k}")]);
        assert_eq!(
            d["critical"]["kind"], "flutter",
            "K_A = {k}: {}",
            d["critical"]
        );
        d["critical"]["speed"].as_f64().unwrap()
    };
    let (u7, u10) = (critical("1e7"), critical("1e10"));
    assert!((u7 - u10).abs() < 1e-3 * u7, "{u7} vs {u10} m/s");
    let m = fw_json(&["modes", "--set", "B.hinge.stiffness=1e10"]);
    let mechanism = m["system"]["mechanism"].as_array().unwrap();
    assert!(mechanism.iter().all(|x| x == false), "{}", m["system"]);
    let f1 = m["system"]["frequencies_hz"][0].as_f64().unwrap();
    assert!((3.70..3.72).contains(&f1), "f1 = {f1} Hz");
}

/// Issue 16 §3: valid fine meshes used to fail ("shift-invert Lanczos …
/// did not converge") when the residual stalled at the shift-invert
/// solve's accuracy above the tolerance.
#[test]
fn a_fine_mesh_converges() {
    let f1 = |m: &Value| m["system"]["frequencies_hz"][0].as_f64().unwrap();
    let (fine, nominal) = (
        f1(&fw_json(&["modes", "--set", "C.mesh=[90,90]"])),
        f1(&fw_json(&["modes"])),
    );
    // Refining C alone moves the first system mode by mesh convergence only.
    assert!(
        (fine - nominal).abs() < 1e-2 * nominal,
        "f1 {fine} vs {nominal} Hz"
    );
}
