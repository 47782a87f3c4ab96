//! `fw simulate` and `fw lco` on the real binary, on the duke lattice at
//! twice its element size with 6 system modes (fast to build): the CSV is
//! streamed with its header and one row per recorded step, the JSON holds
//! the series, a blow-up is exit 1 naming the time, and each bad input is
//! exit 2 with one line naming its key.

mod common;

use std::process::{Command, Output};

use serde_json::Value;

/// Six system modes on the coarse lattice.
const SYSTEM_MODES: [&str; 2] = ["--set", "modes.system_modes=6"];

fn fw(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fw"))
        .args(args)
        .args(common::COARSE_LATTICE)
        .args(SYSTEM_MODES)
        .output()
        .expect("the fw binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn simulate_streams_csv_and_json() {
    let dir = std::env::temp_dir().join(format!("fw-simulate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("run.csv");
    let o = fw(&[
        "simulate",
        "--speed",
        "9",
        "--duration",
        "0.2",
        "--every",
        "2",
        "--set",
        "B.hinge.nonlinearity={kind=\"freeplay\",gap_deg=0.5}",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "time_s");
    assert_eq!(header[1], "w_B.tip_te_m");
    assert!(
        header.contains(&"theta_B.hinge.points[4]_deg"),
        "{header:?}"
    );
    assert!(
        header.contains(&"moment_C.hinge.points[2]_N_m"),
        "{header:?}"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    // 0.2 s at Δt = Δx/U = 2.2578 ms: 89 steps, every 2nd and the start.
    let dt = 0.02032 / 9.0;
    let steps = (0.2f64 / dt).ceil() as usize;
    assert_eq!(rows.len(), steps / 2 + 1);
    assert!((rows[1][0] - 2.0 * dt).abs() < 1e-12);
    assert!(
        rows.iter()
            .all(|r| r.len() == header.len() && r.iter().all(|v| v.is_finite()))
    );
    // The default impulse at B.tip_te starts the motion there.
    assert_eq!(rows[0][1], 0.0);
    assert!(rows[0][2] > 0.0);

    let o = fw(&["simulate", "--speed", "9", "--duration", "0.05", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let d: Value = serde_json::from_slice(&o.stdout).unwrap();
    let n = d["time"].as_array().unwrap().len();
    assert_eq!(n, d["steps"].as_u64().unwrap() as usize + 1);
    assert_eq!(d["sensors"][0]["name"], "B.tip_te");
    assert_eq!(d["sensors"][0]["velocity_m_s"].as_array().unwrap().len(), n);
    assert_eq!(d["hinges"].as_array().unwrap().len(), 8);
    assert_eq!(
        d["provenance"]["source"], "embedded:duke",
        "{}",
        d["provenance"]
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn lco_reports_every_speed_and_a_blow_up_with_its_time() {
    let o = fw(&["lco", "--speeds", "9:13:4", "--duration", "1.0", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let d: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        d["provenance"]["source"], "embedded:duke",
        "{}",
        d["provenance"]
    );
    let p = d["points"].as_array().unwrap();
    assert_eq!(p.len(), 2);
    // Linear hinges: stable below the flutter speed (11.38 m/s on this
    // lattice), diverging above, the time of the blow-up reported.
    assert_eq!(p[0]["response"], "stable", "{}", p[0]);
    assert!(p[0]["diverged_at"].is_null());
    assert_eq!(p[1]["response"], "diverged", "{}", p[1]);
    let t = p[1]["diverged_at"].as_f64().unwrap();
    assert!(t > 0.0 && t < 1.0, "{t}");

    let o = fw(&["simulate", "--speed", "13", "--duration", "1.0"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("diverged at t = ") && e.lines().count() == 1,
        "{e}"
    );
}

#[test]
fn bad_input_is_exit_2_naming_the_key() {
    let cases: [(&[&str], &str); 10] = [
        (
            &["simulate", "--speed", "9", "--duration", "0"],
            "--duration",
        ),
        (&["simulate", "--speed", "-3", "--duration", "1"], "--speed"),
        // Δt = Δx/U does not resolve the kept modes at 1 m/s.
        (&["simulate", "--speed", "1", "--duration", "1"], "--speed"),
        (
            &[
                "simulate",
                "--speed",
                "9",
                "--duration",
                "1",
                "--set",
                "B.hinge.nonlinearity={kind=\"freeplay\",gap_deg=-0.5}",
            ],
            "components[1].hinge.nonlinearity.gap_deg",
        ),
        (
            &[
                "simulate",
                "--speed",
                "9",
                "--duration",
                "1",
                "--set",
                "C.hinge.nonlinearity={kind=\"wobbly\"}",
            ],
            "components[2].hinge.nonlinearity",
        ),
        // 4.4·10⁶ steps held in memory for --json.
        (
            &["simulate", "--speed", "9", "--duration", "1e4", "--json"],
            "--duration",
        ),
        (
            &[
                "simulate",
                "--speed",
                "9",
                "--duration",
                "1",
                "--disturb",
                "kick:1=2",
            ],
            "--disturb",
        ),
        (
            &["lco", "--speeds", "9:13:2", "--duration", "-1"],
            "--duration",
        ),
        // Streamed, but beyond the documented 10⁸ steps (4.4·10⁹ here).
        (
            &[
                "simulate",
                "--speed",
                "9",
                "--duration",
                "1e7",
                "--csv",
                "/dev/null",
            ],
            "--duration",
        ),
        // A speed whose step does not resolve the kept modes.
        (&["lco", "--speeds", "1:9:8", "--duration", "1"], "--speeds"),
    ];
    for (args, key) in cases {
        let o = fw(args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(
            e.starts_with(&format!("error: {key}")) && e.lines().count() == 1,
            "{args:?}: {e}"
        );
    }
}
