//! `allan-studio report` of a unit: every layout and format (JSON, Markdown, CSV with its
//! settings, HTML, PNG), refusals, and README's report block against the program's output.

use std::process::Command;

use crate::common::cli::run;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_allan-studio"))
}

/// Runs a command that must succeed and parses its JSON output.
fn run_json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&crate::common::cli::run_ok(args)).unwrap()
}

#[test]
fn report_of_a_unit_in_every_layout() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut x: u64 = 7;
    for run in ["r1.csv", "r2.csv"] {
        let mut text = String::from("time;gx\n");
        for i in 0..20_000 {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            text.push_str(&format!(
                "{};{}\n",
                format!("{:.3}", i as f64 * 0.01).replace('.', ","),
                (x >> 61) as i64 - 4
            ));
        }
        std::fs::write(d.join(run), text).unwrap();
    }
    let unit = d.join("unit.toml");
    std::fs::write(
        &unit,
        "name = \"U\"\ntime_column = \"time\"\nruns = [\"r1.csv\", \"r2.csv\"]\n[[channel]]\nname = \"G\"\nkind = \"gyro\"\ncolumn = \"gx\"\nscale = 1e-3\nlimits = { N = 1e3 }\n",
    )
    .unwrap();
    let u = unit.to_str().unwrap();
    let doc = run_json(&["report", u, "--format", "json", "--terms", "NB"]);
    let entries = doc["entries"].as_array().unwrap();
    assert_eq!(entries.len(), 4, "2 terms x 2 methods");
    assert_eq!(entries[0]["method"], "mpo");
    let n = entries
        .iter()
        .find(|e| e["term"] == "N" && e["method"] == "mpo")
        .unwrap();
    assert_eq!(n["unit"], "deg/sqrt(h)");
    assert_eq!(n["pass"], true);
    assert_eq!(n["per_run"].as_array().unwrap().len(), 2);
    let un = n["uncertainty"].as_f64().unwrap();
    assert!(
        un > 0.0 && un < n["mean"].as_f64().unwrap(),
        "bootstrap uncertainty {un}"
    );
    let plain = run_json(&[
        "report",
        u,
        "--format",
        "json",
        "--terms",
        "NB",
        "--bootstrap",
        "0",
    ]);
    assert!(
        plain["entries"][0]["uncertainty"].is_null(),
        "--bootstrap 0 gives no uncertainty: {}",
        plain["entries"][0]
    );
    let out = run(&["report", u, "--terms", "NB"]);
    let md = String::from_utf8(out.stdout).unwrap();
    assert!(
        md.contains("| characteristic | unit | G MPO | G LS |"),
        "{md}"
    );
    let out = run(&[
        "report",
        u,
        "--terms",
        "NB",
        "--layout",
        "long",
        "--format",
        "csv",
        "--decimal-comma",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    // The settings first, as comment lines; then the table.
    let (head, csv): (Vec<&str>, Vec<&str>) = text.lines().partition(|l| l.starts_with("# "));
    // What produced the numbers, in this order: the program, the files read with their
    // hashes, where the sample interval came from, the analysis, the fit, the bootstrap,
    // the steps, the points each fit left out, the halves check.
    let at = |prefix: &str| {
        head.iter()
            .position(|l| l.starts_with(prefix))
            .unwrap_or_else(|| panic!("no {prefix:?} line in {text}"))
    };
    let order = [
        at("# Allan Studio "),
        at("# file "),
        at("# sample interval 0.01 s, from each run's time column"),
        at("# estimator oavar"),
        at("# fits MPO and LS, terms NB"),
        at("# bootstrap "),
        at("# preprocess: none"),
        at("# fit points, "),
        at("# stationarity, "),
    ];
    assert!(order.windows(2).all(|w| w[0] < w[1]), "{text}");
    assert_eq!(
        head.iter().filter(|l| l.starts_with("# file ")).count(),
        3,
        "two runs and the unit file: {text}"
    );
    let csv = format!("{}\n", csv.join("\n"));
    assert!(csv.starts_with(
        "unit;channel;kind;run;method;term;value;uncertainty;report_unit;limit;verdict;uncertainty_part;fit_misfit\n"
    ));
    assert!(csv.lines().all(|l| l.split(';').count() == 13), "{csv}");
    assert_eq!(
        csv.lines().count(),
        1 + 4 * 4,
        "4 entries x (2 runs, mean, spread)"
    );
    // The unit file and the runs are never overwritten.
    let out = run(&["report", u, "-o", d.join("r1.csv").to_str().unwrap()]);
    assert!(!out.status.success());
    // The one-file report and the figures, written to files.
    let html = d.join("report.html");
    let out = run(&[
        "report",
        u,
        "--terms",
        "NB",
        "--bootstrap",
        "5",
        "--format",
        "html",
        "-o",
        html.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&html).unwrap();
    assert!(text.contains("<th>G MPO</th><th>G LS</th>"), "{text}");
    assert!(
        text.contains("r1.csv") && text.contains("<td class=num>20000</td><td class=num>0.01</td>")
    );
    assert!(!text.contains("http"));
    let png = d.join("g.png");
    let out = run(&[
        "report",
        u,
        "--terms",
        "NB",
        "--bootstrap",
        "0",
        "--format",
        "png",
        "--channel",
        "G",
        "--width-mm",
        "101.6",
        "--height-mm",
        "50.8",
        "--dpi",
        "200",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = image::open(&png).unwrap();
    // 4 x 2 inches at 200 per inch.
    assert_eq!((img.width(), img.height()), (800, 400));
    // A channel the unit does not have: the error names it and the channels there are.
    let out = run(&[
        "report",
        u,
        "--format",
        "svg",
        "--channel",
        "X",
        "-o",
        d.join("x.svg").to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no channel X in U: it has G"), "{err}");
    assert!(!d.join("x.svg").exists());
}

/// README shows the sample unit's Markdown report as the program prints it now.
#[test]
fn readme_holds_the_sample_report_as_it_prints() {
    let root = env!("CARGO_MANIFEST_DIR");
    let readme = std::fs::read_to_string(format!("{root}/README.md")).unwrap();
    let begin = "<!-- report:begin -->\n```markdown\n";
    let shown = readme
        .split_once(begin)
        .and_then(|(_, rest)| rest.split_once("```\n<!-- report:end -->"))
        .map(|(block, _)| block)
        .expect("README's report block");
    let out = bin()
        .current_dir(root)
        .args(["report", "sample_data/bins/unit.toml"])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(
        shown,
        String::from_utf8(out.stdout).unwrap(),
        "README's report block is stale: paste the output of `allan-studio report sample_data/bins/unit.toml`"
    );
}
