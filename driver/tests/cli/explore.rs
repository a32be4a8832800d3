//! `swingknee explore`: the JSON endpoint against `swingknee evaluate --json`,
//! bad requests, and the server surviving them. The server runs as a
//! subprocess on a free port (`--port 0`, URL parsed from its first line).

use crate::common;

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use serde_json::Value;

/// The server process, killed when dropped.
struct Server {
    child: Child,
    addr: String,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn start(out: &std::path::Path) -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_swingknee"))
        .arg("--fmu")
        .arg(common::fmu())
        .arg("--out")
        .arg(out)
        .args(["explore", "--port", "0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let start = line
        .find("http://")
        .unwrap_or_else(|| panic!("no URL in {line:?}"));
    let url = line[start..].split_whitespace().next().unwrap();
    let addr = url
        .trim_start_matches("http://")
        .trim_end_matches('/')
        .to_string();
    assert!(addr.starts_with("127.0.0.1:"), "{addr}");
    Server { child, addr }
}

/// (status, body) of one request.
fn request(addr: &str, method: &str, path: &str) -> (u16, String) {
    let mut stream = TcpStream::connect(addr).unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(60)))
        .unwrap();
    write!(
        stream,
        "{method} {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    let mut raw = String::new();
    stream.read_to_string(&mut raw).unwrap();
    let (head, body) = raw.split_once("\r\n\r\n").unwrap();
    let status = head.split_whitespace().nth(1).unwrap().parse().unwrap();
    (status, body.to_string())
}

fn get_json(addr: &str, path: &str) -> (u16, Value) {
    let (status, body) = request(addr, "GET", path);
    let value = serde_json::from_str(&body).unwrap_or_else(|e| panic!("{e}: {body}"));
    (status, value)
}

fn evaluate_json(out: &std::path::Path, args: &[&str]) -> Value {
    let done = common::swingknee(out, &[&["--json", "evaluate"], args].concat());
    assert!(
        done.status.success(),
        "{}",
        String::from_utf8_lossy(&done.stderr)
    );
    let v: Value = serde_json::from_slice(&done.stdout).unwrap();
    v["evaluations"][0].clone()
}

#[test]
fn endpoint_matches_evaluate_and_survives_bad_requests() {
    let out = common::scratch("explore");
    let server = start(&out);
    let addr = server.addr.as_str();

    // The page and its assets, served by the binary.
    let (status, page) = request(addr, "GET", "/");
    assert_eq!(status, 200);
    assert!(page.contains("<canvas") && page.contains("/explore.js") && page.contains("/plot.js"));
    for asset in [
        "/explore.js",
        "/plot.js",
        "/explore.css",
        "/api/config",
        "/api/fits",
    ] {
        assert_eq!(request(addr, "GET", asset).0, 200, "{asset}");
    }
    let (_, fits) = get_json(addr, "/api/fits");
    assert!(fits["mr"].is_null(), "no fit.json yet: {fits}");

    // The same metrics as `swingknee evaluate --json`, bit for bit.
    let cases: [(&str, &[&str]); 3] = [
        (
            "/api/simulate?damper=mr&c_o=923.42164&f_c=0&f_o=-97.043426&convention=physical&source=winter&amplitude=1&frequency=1",
            &["--damper", "mr", "--mr", "c_o=923.42164,f_c=0,f_o=-97.043426"],
        ),
        (
            "/api/simulate?damper=mr&c_o=169.845&f_c=2.124&f_o=-153.12&convention=literal",
            &["--damper", "mr", "--convention", "literal"],
        ),
        (
            "/api/simulate?damper=hydraulic&K=1500&l_o=0.208&C=50",
            &["--damper", "hydraulic", "--hydraulic", "K=1500,l_o=0.208,C=50"],
        ),
    ];
    for (path, args) in cases {
        let (status, api) = get_json(addr, path);
        assert_eq!(status, 200, "{api}");
        let cli = evaluate_json(&out, args);
        assert_eq!(api["metrics"], cli["metrics"], "{path}");
        assert_eq!(api["parameters"], cli["parameters"], "{path}");
        let n = api["time"].as_array().unwrap().len();
        assert!(n > 300);
        for key in ["knee_deg", "normal_deg", "damper_force"] {
            assert_eq!(api[key].as_array().unwrap().len(), n, "{key}");
        }
        assert!(api["acceptable"].is_boolean());
        assert_eq!(
            api["acceptable"].as_bool().unwrap(),
            api["reason"].is_null()
        );
    }
    // The fitted MR damper is acceptable; Table 2's hydraulic one in this
    // model is not (it never returns to full extension).
    let (_, fit) = get_json(addr, cases[0].0);
    assert_eq!(fit["acceptable"], true, "{}", fit["reason"]);
    let (_, hyd) = get_json(addr, "/api/simulate?damper=hydraulic");
    assert_eq!(hyd["acceptable"], false);
    assert!(hyd["reason"].as_str().unwrap().contains("full extension"));

    // Scaled Eq. (7) thigh: heel contact moves with the frequency.
    let (status, scaled) = get_json(
        addr,
        "/api/simulate?damper=mr&source=harmonic&amplitude=0.8&frequency=0.85",
    );
    assert_eq!(status, 200, "{scaled}");
    let heel = scaled["heel_contact_s"].as_f64().unwrap();
    assert!((heel - 0.3861 / 0.85).abs() < 1e-3, "{heel}");

    // Bad requests: 4xx with a message, and the server keeps answering.
    let bad = [
        ("/api/simulate?damper=piston", 400, "unknown damper"),
        ("/api/simulate", 400, "missing damper"),
        (
            "/api/simulate?damper=mr&c_o=NaN",
            400,
            "not a finite number",
        ),
        ("/api/simulate?damper=mr&c_o=", 400, "not a number"),
        ("/api/simulate?damper=mr&c_o=abc", 400, "not a number"),
        ("/api/simulate?damper=mr&c_o=1e12", 400, "out of range"),
        ("/api/simulate?damper=mr&f_c=-5", 400, "out of range"),
        ("/api/simulate?damper=mr&K=900", 400, "unknown parameter"),
        ("/api/simulate?damper=mr&frequency=0", 400, "out of range"),
        (
            "/api/simulate?damper=mr&convention=sideways",
            400,
            "unknown convention",
        ),
        (
            "/api/simulate?damper=mr&source=moon",
            400,
            "unknown thigh source",
        ),
        ("/api/simulate?damper=mr&c_o=%zz", 400, "percent-encoding"),
        ("/nothing-here", 404, "no such page"),
    ];
    for (path, code, message) in bad {
        let (status, body) = get_json(addr, path);
        assert_eq!(status, code, "{path}: {body}");
        let error = body["error"].as_str().unwrap_or_default();
        assert!(error.contains(message), "{path}: {error:?}");
    }
    let (status, body) = request(addr, "POST", "/api/simulate?damper=mr");
    assert_eq!(status, 405, "{body}");

    let (status, again) = get_json(addr, cases[0].0);
    assert_eq!(status, 200);
    assert_eq!(again["metrics"], fit["metrics"]);
    assert_eq!(again["knee_deg"], fit["knee_deg"]);

    // The last fit, read from --out/fit.json when asked.
    std::fs::write(
        out.join("fit.json"),
        r#"{"fits": [{"damper": "mr", "parameters": {"c_o": 500.0, "f_c": 1.5, "f_o": -90.0}}]}"#,
    )
    .unwrap();
    let (_, fits) = get_json(addr, "/api/fits");
    assert_eq!(fits["mr"]["c_o"], 500.0);
    assert!(fits["hydraulic"].is_null());
}
