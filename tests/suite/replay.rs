//! `gangway run`'s `replay.html`: written beside the time series (not with `--summary-only`, and
//! once per case of a sweep), self-contained (no load from the network), small, and holding the
//! run's own samples. Where a Chromium can be found (`$CHROME`, `chromium`, `chromium-browser`,
//! `google-chrome`), the page is opened headless with the network shut: it reports no error, the
//! machine it draws from its own scene graph agrees with the run (tip, legs, sea), and two
//! screenshots at two times differ in the 3D view. Without a browser those checks print why they
//! were skipped and pass.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn scratch(case: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gangway-replay-{}-{case}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Eight seconds of heave, sway, roll and pitch; the person walks from t = 1 s to t = 4.6 s:
/// the run tests' scenario, with a description that needs escaping in HTML.
fn scenario() -> String {
    crate::run::SCENARIO.replacen("description = \"test\"", "description = \"replay <test> & check\"", 1)
}

/// The hexapod holding its top platform still, the landing point moving with the ship.
fn hexapod_scenario() -> String {
    scenario().replace("platform = \"level\"", "platform = \"hold\"").replace("frame = \"world\"", "frame = \"ship\"\nz = [{ amplitude = 0.1, period = 5.0 }]")
        + "\n[parameters]\nplatform_kind = \"6ups\"\nh0 = 1.2\nleg_min = 0.40\nleg_max = 2.05\n"
}

/// Ten seconds of a spread sea on the shipped barge, few enough components that the page keeps
/// them all.
fn sea_scenario() -> String {
    let vessel = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/vessels/barge-60m.toml");
    let sea = format!(
        "[sea]\nvessel = {:?}\np_base = [20.0, -6.0, 4.0]\nspectrum = \"jonswap\"\nhs = 2.5\ntp = 8.0\ndirection_deg = 150.0\nspreading = 4.0\ndirections = 3\nfrequencies = 64\nmax_tail_energy = 0.02\n\n[landing]",
        vessel.to_str().unwrap()
    );
    let base = scenario();
    let ship_start = base.find("[ship]").unwrap();
    let landing_start = base.find("[landing]").unwrap();
    let text = format!("{}{}{}", &base[..ship_start], sea, &base[landing_start + "[landing]".len()..]);
    text.replace("duration = 8.0\ntime_step = 0.01", "duration = 10.0\ntime_step = 0.05")
}

/// Runs `text` into `dir/out` with `extra` arguments.
fn run(dir: &Path, text: &str, extra: &[&str]) -> PathBuf {
    let file = dir.join("scenario.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let mut args = vec!["run", file.to_str().unwrap(), "--out", out.to_str().unwrap()];
    args.extend(extra);
    let run = Command::new(env!("CARGO_BIN_EXE_gangway")).args(&args).stdin(Stdio::null()).output().expect("the binary runs");
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    out
}

/// The JSON the page carries.
fn replay_data(html: &str) -> serde_json::Value {
    let opening = "<script type=\"application/json\" id=\"replay-data\">";
    let start = html.find(opening).expect("the data element") + opening.len();
    let end = start + html[start..].find("</script>").unwrap();
    serde_json::from_str(&html[start..end]).expect("the data is JSON")
}

fn numbers(value: &serde_json::Value) -> Vec<f64> {
    value.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// The time series' columns by name.
fn columns(path: &Path) -> std::collections::BTreeMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let names: Vec<String> = lines.next().unwrap().split(',').map(str::to_owned).collect();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    for line in lines {
        for (column, value) in columns.iter_mut().zip(line.split(',')) {
            column.push(value.parse().unwrap());
        }
    }
    names.into_iter().zip(columns).collect()
}

#[test]
fn a_run_writes_a_self_contained_replay_of_its_own_samples() {
    // The page loads nothing: no script or stylesheet from a file or the network, no URL but the
    // XHTML namespace inside three.js; it keeps three.js's licence, and stays under 1 MB.
    let dir = scratch("contained");
    let out = run(&dir, &scenario(), &[]);
    let path = out.join("replay.html");
    let html = std::fs::read_to_string(&path).expect("replay.html is written");
    let size = html.len();
    assert!(size < 1_000_000, "replay.html is {size} bytes");
    assert!(html.contains("<title>gangway replay: replay &lt;test&gt; &amp; check</title>"));
    for tag in html.match_indices("<script").map(|(k, _)| &html[k..k + html[k..].find('>').unwrap()]) {
        assert!(!tag.contains("src"), "an external script: {tag}");
    }
    for forbidden in ["<link", "<iframe", "<img", "@import", "url("] {
        assert!(!html.contains(forbidden), "{forbidden} in replay.html");
    }
    let licence_start = html.find("<!-- three.js r170").expect("the licence comment");
    let licence_end = licence_start + html[licence_start..].find("-->").unwrap();
    assert!(html[licence_start..licence_end].contains("Permission is hereby granted, free of charge"));
    for (at, _) in html.match_indices("http") {
        let url = &html[at..(at + 40).min(html.len())];
        let in_licence = (licence_start..licence_end).contains(&at);
        assert!(in_licence || !(url.starts_with("https://") || url.starts_with("http://")) || url.starts_with("http://www.w3.org/1999/xhtml"), "a URL: {url}");
    }

    // At most 25 frames a second, the last sample among them, and every frame one of the run's
    // samples: its time, leg lengths and forces those of the time series at that time.
    let data = replay_data(&html);
    let frames = &data["frames"];
    let t = numbers(&frames["t"]);
    assert_eq!(frames["count"].as_u64().unwrap() as usize, t.len());
    assert_eq!(t.len(), 201, "8 s at 25 frames a second and t = 0");
    assert_eq!((t[0], *t.last().unwrap()), (0.0, 8.0));
    assert!(t.windows(2).all(|w| w[1] - w[0] >= 0.04 - 1e-9));
    let series = columns(&out.join("timeseries.csv"));
    let (lengths, forces) = (numbers(&frames["leg_lengths"]), numbers(&frames["legs"]));
    for (k, time) in t.iter().enumerate() {
        let row = series["t"].iter().position(|x| (x - time).abs() < 1e-9).expect("a sample at the frame's time");
        for leg in 0..3 {
            let (length, force) = (series[&format!("l{}", leg + 1)][row], series[&format!("F{}", leg + 1)][row]);
            assert!((lengths[3 * k + leg] - length).abs() <= 0.5e-4 + 1e-12, "t = {time}: l{}", leg + 1);
            assert!((forces[3 * k + leg] - force).abs() <= 0.5 + 1e-9, "t = {time}: F{}", leg + 1);
        }
    }
    assert_eq!(data["leg_count"], 3);
    assert!(data["sea"].is_null());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_summary_only_run_writes_no_replay_and_a_sweep_one_per_case() {
    // `--summary-only` writes summary.json alone; a sweep's cases each replay their own run.
    let dir = scratch("summary-sweep");
    let short = scenario().replace("duration = 8.0", "duration = 1.0");
    let out = run(&dir, &short, &["--summary-only"]);
    assert!(!out.join("replay.html").exists());
    let sweep = short + "\n[sweep]\nm_pp = [0, 80]\n";
    let out = run(&dir, &sweep, &[]);
    for case in ["m_pp=0", "m_pp=80"] {
        let html = std::fs::read_to_string(out.join(case).join("replay.html")).unwrap_or_else(|e| panic!("{case}: {e}"));
        assert_eq!(replay_data(&html)["person_mass"].as_f64(), Some(case[5..].parse().unwrap()));
    }
    assert!(!out.join("replay.html").exists(), "a sweep replays its cases, not itself");
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---- the page in a headless browser

/// A Chromium to open the page with: `$CHROME`, or the first of the usual names on the PATH.
fn browser() -> Option<PathBuf> {
    if let Some(chrome) = std::env::var_os("CHROME") {
        let path = PathBuf::from(chrome);
        return path.is_file().then_some(path);
    }
    let path = std::env::var_os("PATH")?;
    ["chromium", "chromium-browser", "google-chrome", "google-chrome-stable"]
        .iter()
        .flat_map(|name| std::env::split_paths(&path).map(move |dir| dir.join(name)))
        .find(|candidate| candidate.is_file())
}

/// The browser, or `None` after saying why the test is skipped.
fn browser_or_skip(test: &str) -> Option<PathBuf> {
    let found = browser();
    if found.is_none() {
        // Straight to the process's stderr, past the test harness's capture, so that a CI log
        // shows the skip.
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED {test}: no Chromium found ($CHROME, chromium, chromium-browser, google-chrome on the PATH); \
             `apt-get install chromium` (Debian) runs it. The replay's file checks ran."
        );
    }
    found
}

/// What a headless Chromium printed for `page#fragment`, with `mode` (`--dump-dom`, or
/// `--screenshot=FILE`); the network is shut (every host resolves to nothing), WebGL runs on
/// SwiftShader (no GPU needed), and each call has a profile of its own.
fn headless(chrome: &Path, page: &Path, fragment: &str, mode: &str) -> (String, String) {
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let profile = page.with_file_name(format!("profile-{}", CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed)));
    let url = format!("file://{}#{fragment}", page.display());
    let mut child = Command::new(chrome)
        .args([
            "--headless=new",
            "--no-sandbox",
            "--disable-gpu",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--hide-scrollbars",
            "--no-first-run",
            "--disable-extensions",
            "--host-resolver-rules=MAP * ~NOTFOUND",
            "--enable-logging=stderr",
            "--v=0",
            "--window-size=1280,800",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(mode)
        .arg(&url)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the browser starts");
    let (stdout, stderr) = (child.stdout.take().unwrap(), child.stderr.take().unwrap());
    let read = |mut stream: Box<dyn std::io::Read + Send>| {
        std::thread::spawn(move || {
            let mut text = String::new();
            let _ = stream.read_to_string(&mut text);
            text
        })
    };
    let (stdout, stderr) = (read(Box::new(stdout)), read(Box::new(stderr)));
    let started = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed() > Duration::from_secs(90) {
            let _ = child.kill();
            panic!("{} did not finish {url} within 90 s", chrome.display());
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let _ = std::fs::remove_dir_all(&profile);
    (stdout.join().unwrap(), stderr.join().unwrap())
}

/// The console's complaints in a browser's log: uncaught exceptions and console errors.
fn console_errors(log: &str) -> Vec<&str> {
    log.lines().filter(|line| line.contains("ERROR:CONSOLE") || (line.contains("CONSOLE") && (line.contains("Uncaught") || line.contains("Error:")))).collect()
}

/// The attributes of the page's `<body>` after it ran: its status and its checks against the run.
fn body_of(chrome: &Path, page: &Path, fragment: &str) -> std::collections::BTreeMap<String, String> {
    let (dom, log) = headless(chrome, page, fragment, "--dump-dom");
    assert!(console_errors(&log).is_empty(), "console errors: {:?}", console_errors(&log));
    let start = dom.find("<body").unwrap_or_else(|| panic!("no <body> in the dumped page; the browser said:\n{log}"));
    let tag = &dom[start..start + dom[start..].find('>').unwrap()];
    let mut attributes = std::collections::BTreeMap::new();
    for part in tag.split("\" ").map(|p| p.trim_start_matches("<body").trim()) {
        if let Some((name, value)) = part.split_once("=\"") {
            attributes.insert(name.to_owned(), value.trim_end_matches('"').to_owned());
        }
    }
    assert_eq!(attributes.get("data-status").map(String::as_str), Some("ready"), "the page did not come up: {tag}\n{log}");
    attributes
}

fn millimetres(attributes: &std::collections::BTreeMap<String, String>, name: &str) -> f64 {
    attributes.get(name).unwrap_or_else(|| panic!("{name} missing")).parse().unwrap()
}

/// An RGB picture.
struct Picture {
    width: usize,
    height: usize,
    pixels: Vec<[u8; 3]>,
}

/// A PNG of 8-bit RGB or RGBA, not interlaced (what Chromium writes): its chunks, zlib's inflate,
/// and the five row filters of the PNG specification (§9).
fn read_png(bytes: &[u8]) -> Picture {
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"), "not a PNG");
    let (mut at, mut header, mut data) = (8, None, Vec::new());
    while at + 8 <= bytes.len() {
        let length = u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
        let (kind, body) = (&bytes[at + 4..at + 8], &bytes[at + 8..at + 8 + length]);
        match kind {
            b"IHDR" => header = Some((u32::from_be_bytes(body[0..4].try_into().unwrap()) as usize, u32::from_be_bytes(body[4..8].try_into().unwrap()) as usize, body[8], body[9], body[12])),
            b"IDAT" => data.extend_from_slice(body),
            b"IEND" => break,
            _ => {}
        }
        at += 12 + length;
    }
    let (width, height, depth, colour, interlace) = header.expect("an IHDR chunk");
    let channels = match (depth, colour, interlace) {
        (8, 2, 0) => 3,
        (8, 6, 0) => 4,
        other => panic!("a PNG of depth, colour type, interlace {other:?}: not read here"),
    };
    let raw = miniz_oxide::inflate::decompress_to_vec_zlib(&data).expect("the image data inflates");
    let stride = width * channels;
    assert_eq!(raw.len(), height * (stride + 1));
    let mut image = vec![0u8; height * stride];
    for y in 0..height {
        let (filter, line) = (raw[y * (stride + 1)], &raw[y * (stride + 1) + 1..(y + 1) * (stride + 1)]);
        for x in 0..stride {
            let a = if x >= channels { image[y * stride + x - channels] } else { 0 } as i16;
            let b = if y > 0 { image[(y - 1) * stride + x] } else { 0 } as i16;
            let c = if x >= channels && y > 0 { image[(y - 1) * stride + x - channels] } else { 0 } as i16;
            let predictor = match filter {
                0 => 0,
                1 => a,
                2 => b,
                3 => (a + b) / 2,
                4 => {
                    let p = a + b - c;
                    let (pa, pb, pc) = ((p - a).abs(), (p - b).abs(), (p - c).abs());
                    if pa <= pb && pa <= pc {
                        a
                    } else if pb <= pc {
                        b
                    } else {
                        c
                    }
                }
                other => panic!("PNG row filter {other}"),
            };
            image[y * stride + x] = line[x].wrapping_add(predictor as u8);
        }
    }
    let pixels = image.chunks(channels).map(|p| [p[0], p[1], p[2]]).collect();
    Picture { width, height, pixels }
}

/// A screenshot of `page#t=SECONDS`.
fn screenshot(chrome: &Path, page: &Path, seconds: f64) -> Picture {
    let file = page.with_file_name(format!("shot-{seconds}.png"));
    let (_, log) = headless(chrome, page, &format!("t={seconds}"), &format!("--screenshot={}", file.display()));
    assert!(console_errors(&log).is_empty(), "console errors: {:?}", console_errors(&log));
    read_png(&std::fs::read(&file).unwrap_or_else(|e| panic!("no screenshot {}: {e}\n{log}", file.display())))
}

/// The 3D view's part of a 1280×800 screenshot: right of the panel (which is 334 px wide).
fn in_view(picture: &Picture) -> impl Iterator<Item = &[u8; 3]> + '_ {
    picture.pixels.iter().enumerate().filter(move |(k, _)| k % picture.width >= 360).map(|(_, p)| p)
}

/// The share of the view that is not the page's background, and how many colours it has.
fn drawn(picture: &Picture) -> (f64, usize) {
    let background = [0x1c, 0x23, 0x2b];
    let (mut total, mut other) = (0usize, 0usize);
    let mut colours = std::collections::BTreeSet::new();
    for p in in_view(picture) {
        total += 1;
        if p.iter().zip(background).any(|(a, b)| a.abs_diff(b) > 12) {
            other += 1;
        }
        colours.insert(*p);
    }
    (other as f64 / total as f64, colours.len())
}

#[test]
fn the_replay_renders_the_run_in_a_headless_browser() {
    // The page comes up without an error, the tip it draws through its scene graph is the run's
    // landing point plus tip error at every frame and its legs are the run's leg lengths (to
    // 1 mm, the frames' rounding is 0.1 mm); two screenshots (t = 1 s, the person setting off, and
    // t = 6 s, at the far end, the deck heaved) are drawn and differ in the 3D view.
    let dir = scratch("browser");
    let out = run(&dir, &scenario(), &[]);
    let Some(chrome) = browser_or_skip("the_replay_renders_the_run_in_a_headless_browser") else {
        std::fs::remove_dir_all(&dir).unwrap();
        return;
    };
    let page = out.join("replay.html");
    let body = body_of(&chrome, &page, "t=2.5");
    assert!(millimetres(&body, "data-tip-mismatch-mm") < 1.0, "{body:?}");
    assert!(millimetres(&body, "data-leg-mismatch-mm") < 1.0, "{body:?}");
    let (early, late) = (screenshot(&chrome, &page, 1.0), screenshot(&chrome, &page, 6.0));
    assert_eq!((early.width, early.height), (1280, 800));
    for (name, picture) in [("t = 1 s", &early), ("t = 6 s", &late)] {
        let (share, colours) = drawn(picture);
        assert!(share > 0.05 && colours > 200, "{name}: the view looks blank ({:.1} % drawn, {colours} colours)", 100.0 * share);
    }
    let changed = in_view(&early).zip(in_view(&late)).filter(|(a, b)| a.iter().zip(b.iter()).any(|(x, y)| x.abs_diff(*y) > 24)).count();
    let share = changed as f64 / in_view(&early).count() as f64;
    assert!(share > 0.005, "the two times look the same in the 3D view ({:.3} % of it changed)", 100.0 * share);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_replay_renders_a_hexapod_and_a_sea_in_a_headless_browser() {
    // The six-legged platform with a landing point that moves with the ship, and a sea: each page
    // comes up, agrees with its run (tip and legs to 1 mm; the elevation its components sum at
    // the vessel's reference point O to the run's record there, to 1 mm), and is drawn.
    let dir = scratch("hexapod-sea");
    let Some(chrome) = browser_or_skip("the_replay_renders_a_hexapod_and_a_sea_in_a_headless_browser") else {
        // The pages are still written and hold six legs and a sea.
        let out = run(&dir, &hexapod_scenario(), &[]);
        assert_eq!(replay_data(&std::fs::read_to_string(out.join("replay.html")).unwrap())["leg_count"], 6);
        std::fs::remove_dir_all(&dir).unwrap();
        return;
    };
    for (case, text) in [("hexapod", hexapod_scenario()), ("sea", sea_scenario())] {
        let case_dir = dir.join(case);
        std::fs::create_dir_all(&case_dir).unwrap();
        let out = run(&case_dir, &text, &[]);
        let page = out.join("replay.html");
        let data = replay_data(&std::fs::read_to_string(&page).unwrap());
        let body = body_of(&chrome, &page, "t=3");
        assert!(millimetres(&body, "data-tip-mismatch-mm") < 1.0, "{case}: {body:?}");
        assert!(millimetres(&body, "data-leg-mismatch-mm") < 1.0, "{case}: {body:?}");
        if case == "sea" {
            assert_eq!(data["sea"]["component_count"], data["sea"]["all_components"], "every component kept");
            assert!(millimetres(&body, "data-sea-mismatch-mm") < 1.0, "{body:?}");
        } else {
            assert_eq!(data["leg_count"], 6);
        }
        let (share, colours) = drawn(&screenshot(&chrome, &page, 3.0));
        assert!(share > 0.05 && colours > 200, "{case}: the view looks blank ({:.1} % drawn, {colours} colours)", 100.0 * share);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
