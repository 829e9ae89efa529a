//! The scipy comparison shared by the modal benches: writes K and M as Matrix Market files,
//! times `scipy.sparse.linalg.eigsh` on them (benches/scipy_eigsh.py, median of 3 runs) with deckspec's shift,
//! and prints the speed ratio and the largest frequency difference. Skipped, with a line
//! saying why, when python3 or scipy is missing or when `env_skip` is set to 0.

use std::process::Command;

use deckspec::modes::ModalAnalysis;

/// Compares `a` (30 modes, eigen solve `eig_only` seconds) with scipy on the same K and M.
pub fn compare(a: &ModalAnalysis, eig_only: f64, env_skip: &str) -> anyhow::Result<()> {
    if std::env::var(env_skip).is_ok_and(|v| v == "0") {
        return Ok(());
    }
    let dir = std::env::temp_dir().join(format!("deckspec-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    deckspec::assembly::write_matrix_market(&a.system.k, &dir.join("K.mtx"))?;
    deckspec::assembly::write_matrix_market(&a.system.m, &dir.join("M.mtx"))?;
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/benches/scipy_eigsh.py");
    let out = Command::new("python3")
        .arg(script)
        .arg(&dir)
        .arg("30")
        .arg(format!("{}", a.modes.stats.shift))
        .output();
    match out {
        Ok(o) if o.status.success() => {
            let v: serde_json::Value = serde_json::from_slice(&o.stdout)?;
            let secs = v["seconds"].as_f64().unwrap_or(f64::NAN);
            let f: Vec<f64> = v["frequencies_hz"]
                .as_array()
                .map(|a| a.iter().filter_map(serde_json::Value::as_f64).collect())
                .unwrap_or_default();
            let dev =
                f.iter().enumerate().map(|(i, fs)| ((a.frequency_hz(i) - fs) / fs).abs()).fold(0.0, f64::max);
            let runs: Vec<String> = v["runs_s"]
                .as_array()
                .map(|a| a.iter().filter_map(serde_json::Value::as_f64).map(|t| format!("{t:.3}")).collect())
                .unwrap_or_default();
            println!(
                "scipy eigsh(K, k=30, M=M, sigma={:.3e}): median {secs:.3} s (runs {} s); deckspec eigen solve is {:.1}× faster (target ≥ 5×); max relative frequency difference {dev:.2e}; scipy's max residual {:.2e}",
                a.modes.stats.shift,
                runs.join(", "),
                secs / eig_only,
                v["max_residual"].as_f64().unwrap_or(f64::NAN)
            );
        }
        Ok(o) => println!(
            "scipy comparison skipped: {}",
            String::from_utf8_lossy(&o.stderr).lines().last().unwrap_or("")
        ),
        Err(e) => println!("scipy comparison skipped: python3 not runnable ({e})"),
    }
    let _ = std::fs::remove_dir_all(&dir);
    Ok(())
}
