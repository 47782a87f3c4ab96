//! Regression tests of issue 16, section 1 (unsafe answers), on the real
//! binary: a system already unstable at the first speed of a sweep is
//! reported as "unstable below the sweep range" with its branches, never
//! as a later crossing. Reproductions from the issue:
//! `--speeds 15:40:0.25` (branch 2 unstable from 11.35 m/s), a dense
//! fluid (`flow.density = 1e3`), a hinge without stiffness (divergent at the
//! first speed) and a fold-angle study across the angle where the first
//! speed turns unstable.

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
