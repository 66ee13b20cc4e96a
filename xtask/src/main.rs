//! Build tasks: `cargo xtask web` builds the site into `dist/`,
//! `cargo xtask serve [--port N]` builds it and serves it on 127.0.0.1.
//!
//! The wasm32 target comes from rustup where it is installed; otherwise from
//! Debian's rustc-web with the std sources (built with `-Zbuild-std`, see
//! shared TOOLCHAIN.md). Where neither is there, it tries to set one up and
//! otherwise stops naming exactly what is missing.

use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::{Duration, Instant};

const TARGET: &str = "wasm32-unknown-unknown";
const WASM_TARGET_DIR: &str = "target-wasm";
/// The wasm-bindgen version; must equal the `wasm-bindgen` pin in the root Cargo.toml.
const WASM_BINDGEN: &str = "0.2.130";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("web") => build_web(&args[1..]).map(|_| ()),
        Some("serve") => serve_cmd(&args[1..]),
        _ => Err("usage: cargo xtask web [--wasm-opt] [--keep-names] | cargo xtask serve [--port 8080] [--no-build] [--wasm-opt]".into()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

/// How to build for wasm32 on this machine.
enum Toolchain {
    /// rustup with the wasm32 target installed.
    Rustup,
    /// Debian's rustc-web + rust-web-src: build std from source.
    DebianBuildStd,
}

fn run_status(cmd: &mut Command) -> bool {
    cmd.status().map(|s| s.success()).unwrap_or(false)
}

fn rustup_has_target() -> bool {
    Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output()
        .map(|o| {
            String::from_utf8_lossy(&o.stdout)
                .lines()
                .any(|l| l.trim() == TARGET)
        })
        .unwrap_or(false)
}

fn debian_ready() -> bool {
    Path::new("/usr/lib/rustlib/src/rust/library/std").is_dir()
        && Path::new("/usr/bin/cargo").exists()
        && Path::new("/usr/bin/rustc").exists()
        && which("wasm-ld")
}

fn which(tool: &str) -> bool {
    std::env::var_os("PATH")
        .map(|p| std::env::split_paths(&p).any(|d| d.join(tool).is_file()))
        .unwrap_or(false)
}

/// Runs a command with a time limit; false on failure or timeout.
fn run_with_timeout(cmd: &mut Command, limit: Duration) -> bool {
    let Ok(mut child) = cmd.spawn() else {
        return false;
    };
    let start = Instant::now();
    loop {
        match child.try_wait() {
            Ok(Some(status)) => return status.success(),
            Ok(None) if start.elapsed() < limit => std::thread::sleep(Duration::from_millis(200)),
            _ => {
                // Timed out (or try_wait failed): stop and reap it. A kill that
                // fails means it has already exited, which is what we want.
                if child.kill().is_ok() {
                    child.wait().ok();
                }
                return false;
            }
        }
    }
}

fn toolchain() -> Result<Toolchain, String> {
    if rustup_has_target() {
        return Ok(Toolchain::Rustup);
    }
    if debian_ready() {
        return Ok(Toolchain::DebianBuildStd);
    }
    if which("rustup") {
        eprintln!("xtask: installing the {TARGET} target with rustup (up to 2 minutes)...");
        if run_with_timeout(
            Command::new("rustup").args(["target", "add", TARGET]),
            Duration::from_secs(120),
        ) && rustup_has_target()
        {
            return Ok(Toolchain::Rustup);
        }
        eprintln!("xtask: rustup could not install {TARGET}; trying Debian's rustc-web");
    }
    let is_root = Command::new("id")
        .arg("-u")
        .output()
        .map(|o| o.stdout.starts_with(b"0"))
        .unwrap_or(false);
    if is_root && which("apt-get") {
        eprintln!("xtask: apt-get install rustc-web cargo-web rust-web-src lld ...");
        if !run_status(Command::new("apt-get").arg("update").arg("-qq")) {
            eprintln!("xtask: apt-get update failed; trying the install with the old lists");
        }
        let ok = run_status(
            Command::new("apt-get")
                .args([
                    "install",
                    "-y",
                    "-qq",
                    "rustc-web",
                    "cargo-web",
                    "rust-web-src",
                    "lld",
                ])
                .env("DEBIAN_FRONTEND", "noninteractive"),
        );
        if ok && debian_ready() {
            return Ok(Toolchain::DebianBuildStd);
        }
    }
    Err(format!(
        "no Rust toolchain for {TARGET} here. Either `rustup target add {TARGET}`, \
         or (Debian 12) as root: `apt-get install rustc-web cargo-web rust-web-src lld` \
         (gives /usr/bin/cargo, /usr/lib/rustlib/src/rust and wasm-ld)"
    ))
}

fn build_wasm(root: &Path) -> Result<PathBuf, String> {
    let tc = toolchain()?;
    let build = [
        "build",
        "--lib",
        "--target",
        TARGET,
        "--profile",
        "web",
        "--target-dir",
        WASM_TARGET_DIR,
        "--no-default-features",
        "--features",
        "viewer",
    ];
    let mut cmd;
    match tc {
        Toolchain::Rustup => {
            cmd = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
            cmd.args(build);
        }
        Toolchain::DebianBuildStd => {
            cmd = Command::new("/usr/bin/cargo");
            let path = std::env::var("PATH").unwrap_or_default();
            cmd.args(build)
                .arg("-Zbuild-std=std,panic_abort")
                .env("PATH", format!("/usr/bin:{path}"))
                .env("RUSTC", "/usr/bin/rustc")
                .env("RUSTC_BOOTSTRAP", "1")
                .env("CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_LINKER", "wasm-ld")
                .env_remove("RUSTUP_TOOLCHAIN")
                .env_remove("RUSTC_WRAPPER");
        }
    }
    // WebAssembly SIMD (simd128): every browser with WebGPU or WebGL2 of the
    // last years has it (Chrome 91, Firefox 89, Safari 16.4). With it
    // fearless_simd (epaint's glyph rasteriser, vello_cpu) compiles its
    // simd128 code instead of a scalar fallback that was a fifth of the module.
    cmd.current_dir(root).env_remove("CARGO_TARGET_DIR").env(
        "CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS",
        "-Ctarget-feature=+simd128",
    );
    eprintln!(
        "xtask: building the wasm library ({})",
        match tc {
            Toolchain::Rustup => "rustup target",
            Toolchain::DebianBuildStd => "Debian rustc-web, -Zbuild-std",
        }
    );
    if !run_status(&mut cmd) {
        return Err("the wasm build failed (see the compiler output above)".into());
    }
    Ok(root
        .join(WASM_TARGET_DIR)
        .join(TARGET)
        .join("web")
        .join("tiltlab.wasm"))
}

fn check_bindgen_pin(root: &Path) -> Result<(), String> {
    let toml =
        std::fs::read_to_string(root.join("Cargo.toml")).map_err(|e| format!("Cargo.toml: {e}"))?;
    let pin = format!("wasm-bindgen = \"={WASM_BINDGEN}\"");
    if toml.contains(&pin) {
        Ok(())
    } else {
        Err(format!(
            "Cargo.toml must pin `{pin}` to match xtask's wasm-bindgen-cli-support"
        ))
    }
}

fn gzip(bytes: &[u8]) -> std::io::Result<Vec<u8>> {
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
    e.write_all(bytes)?;
    e.finish()
}

/// Brotli at its best quality (11) with a 4 MB window.
fn brotli(bytes: &[u8]) -> std::io::Result<Vec<u8>> {
    let mut out = Vec::new();
    let params = brotli::enc::BrotliEncoderParams {
        quality: 11,
        lgwin: 22,
        ..Default::default()
    };
    brotli::BrotliCompress(&mut &bytes[..], &mut out, &params)?;
    Ok(out)
}

/// Finds a working wasm-opt (binaryen >= 110; Debian's 108 breaks the module).
fn wasm_opt(root: &Path) -> Option<PathBuf> {
    let local = root.join("node_modules/.bin/wasm-opt");
    let candidates = [local, PathBuf::from("wasm-opt")];
    candidates.into_iter().find(|c| {
        Command::new(c)
            .arg("--version")
            .output()
            .ok()
            .and_then(|o| {
                let v = String::from_utf8_lossy(&o.stdout).to_string();
                v.split_whitespace().find_map(|w| w.parse::<u32>().ok())
            })
            .is_some_and(|v| v >= 110)
    })
}

fn build_web(args: &[String]) -> Result<PathBuf, String> {
    let root = root();
    check_bindgen_pin(&root)?;
    let wasm = build_wasm(&root)?;
    let dist = root.join("dist");
    match std::fs::remove_dir_all(&dist) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            return Err(format!("{}: {e}", dist.display()));
        }
        _ => {}
    }
    std::fs::create_dir_all(&dist).map_err(|e| format!("dist: {e}"))?;
    eprintln!("xtask: wasm-bindgen {WASM_BINDGEN}");
    let mut b = wasm_bindgen_cli_support::Bindgen::new();
    b.input_path(&wasm)
        .out_name("tiltlab")
        .typescript(false)
        // `--keep-names` keeps the function names (for twiggy and
        // scripts/wasm_size.sh; about 1 MB more raw).
        .remove_name_section(!args.iter().any(|a| a == "--keep-names"))
        .remove_producers_section(true);
    b.web(true).map_err(|e| e.to_string())?;
    b.omit_default_module_path(false);
    b.generate(&dist)
        .map_err(|e| format!("wasm-bindgen: {e}"))?;
    let bg = dist.join("tiltlab_bg.wasm");
    // wasm-opt -Oz is off by default: measured on this module it takes about
    // 12 minutes on 2 cores and, while it shrinks the raw file by 11 %, the
    // gzipped download (what the browser fetches) grows by 7 %
    // (2.46 -> 2.63 MB). `--wasm-opt` still runs it; `--no-opt` is accepted
    // for older scripts and changes nothing.
    if !args.iter().any(|a| a == "--wasm-opt") {
        eprintln!("xtask: not running wasm-opt (it makes the gzipped download larger here; --wasm-opt to run it)");
    } else if let Some(opt) = wasm_opt(&root) {
        eprintln!("xtask: {} -Oz", opt.display());
        let tmp = dist.join("tiltlab_opt.wasm");
        let ok = run_status(
            Command::new(&opt)
                .arg("-Oz")
                .arg("--enable-bulk-memory")
                .arg("--enable-nontrapping-float-to-int")
                .arg("--enable-sign-ext")
                .arg("--enable-mutable-globals")
                .arg(&bg)
                .arg("-o")
                .arg(&tmp),
        );
        if ok {
            std::fs::rename(&tmp, &bg).map_err(|e| e.to_string())?;
        } else {
            eprintln!("xtask: wasm-opt failed; keeping the unoptimised module");
        }
    } else {
        eprintln!("xtask: no wasm-opt >= 110 found (`npm install binaryen@132` gives one); the module is not size-optimised");
    }
    std::fs::copy(root.join("index.html"), dist.join("index.html"))
        .map_err(|e| format!("index.html: {e}"))?;
    let web = root.join("web");
    if let Ok(entries) = std::fs::read_dir(&web) {
        for e in entries.flatten() {
            if e.path().is_file() {
                std::fs::copy(e.path(), dist.join(e.file_name()))
                    .map_err(|err| format!("{}: {err}", e.path().display()))?;
            }
        }
    }
    // The propeller tables the web build fetches when one is first chosen
    // (not part of the page's download).
    let props = dist.join("assets/propellers");
    std::fs::create_dir_all(&props).map_err(|e| format!("{}: {e}", props.display()))?;
    let mut fetched = 0;
    for e in std::fs::read_dir(root.join("assets/propellers"))
        .map_err(|e| format!("assets/propellers: {e}"))?
        .flatten()
    {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with("apc_") && name.ends_with(".csv") {
            std::fs::copy(e.path(), props.join(&name))
                .map_err(|err| format!("{}: {err}", e.path().display()))?;
            fetched += 1;
        }
    }
    eprintln!("xtask: {fetched} propeller tables in dist/assets/propellers (fetched when chosen)");
    // Every file also precompressed, gzip and Brotli, beside it (for
    // `cargo xtask serve` and any static host that serves such files); what
    // the page downloads is the top-level files.
    let mut total = [0usize; 3];
    let mut report = Vec::new();
    let mut files: Vec<_> = std::fs::read_dir(&dist)
        .map_err(|e| e.to_string())?
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    let tables: Vec<_> = std::fs::read_dir(&props)
        .map_err(|e| e.to_string())?
        .flatten()
        .map(|e| e.path())
        .collect();
    let t0 = Instant::now();
    for p in files.iter().chain(&tables) {
        let bytes = std::fs::read(p).map_err(|e| e.to_string())?;
        let gz = gzip(&bytes).map_err(|e| format!("gzip {}: {e}", p.display()))?;
        let br = brotli(&bytes).map_err(|e| format!("brotli {}: {e}", p.display()))?;
        for (ext, data) in [("gz", &gz), ("br", &br)] {
            let mut name = p.clone().into_os_string();
            name.push(format!(".{ext}"));
            std::fs::write(&name, data).map_err(|e| format!("{}: {e}", p.display()))?;
        }
        if files.contains(p) {
            total[0] += bytes.len();
            total[1] += gz.len();
            total[2] += br.len();
            report.push(format!(
                "  {:<24} {:>10} B raw {:>10} B gzip {:>10} B brotli",
                p.file_name().unwrap_or_default().to_string_lossy(),
                bytes.len(),
                gz.len(),
                br.len()
            ));
        }
    }
    for l in &report {
        eprintln!("{l}");
    }
    eprintln!(
        "  {:<24} {:>10} B raw {:>10} B gzip {:>10} B brotli ({:.2} MB as served to a browser \
         that takes Brotli, {:.2} MB gzip; budget 2.00 MB; compressed in {:.0} s)",
        "total",
        total[0],
        total[1],
        total[2],
        total[2] as f64 / 1e6,
        total[1] as f64 / 1e6,
        t0.elapsed().as_secs_f64()
    );
    std::fs::write(
        dist.join("size.json"),
        format!(
            "{{\"raw_bytes\": {}, \"gzip_bytes\": {}, \"brotli_bytes\": {}}}\n",
            total[0], total[1], total[2]
        ),
    )
    .map_err(|e| e.to_string())?;
    eprintln!("xtask: site built in {}", dist.display());
    Ok(dist)
}

fn serve_cmd(args: &[String]) -> Result<(), String> {
    let mut port = 8080u16;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if a == "--port" {
            let v = it.next().ok_or("--port needs a number")?;
            port = v
                .parse()
                .map_err(|_| format!("--port: not a port number: {v}"))?;
        }
    }
    let dist = if args.iter().any(|a| a == "--no-build") {
        root().join("dist")
    } else {
        build_web(args)?
    };
    if !dist.join("index.html").exists() {
        return Err(format!(
            "{} has no index.html: run `cargo xtask web` first",
            dist.display()
        ));
    }
    let listener =
        TcpListener::bind(("127.0.0.1", port)).map_err(|e| format!("127.0.0.1:{port}: {e}"))?;
    eprintln!(
        "xtask: serving {} on http://127.0.0.1:{port}/ (Ctrl-C stops)",
        dist.display()
    );
    for stream in listener.incoming().flatten() {
        let dist = dist.clone();
        std::thread::spawn(move || {
            // A failed request is reported and the server goes on; a browser
            // closing or idling out a connection is routine and stays quiet.
            use std::io::ErrorKind::{BrokenPipe, ConnectionReset, TimedOut, WouldBlock};
            if let Err(e) = handle(stream, &dist) {
                if !matches!(
                    e.kind(),
                    BrokenPipe | ConnectionReset | TimedOut | WouldBlock
                ) {
                    eprintln!("xtask serve: {e}");
                }
            }
        });
    }
    Ok(())
}

fn content_type(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()).unwrap_or("") {
        "html" => "text/html; charset=utf-8",
        "js" => "text/javascript; charset=utf-8",
        "wasm" => "application/wasm",
        "json" => "application/json",
        "css" => "text/css",
        "png" => "image/png",
        "svg" => "image/svg+xml",
        "toml" => "text/plain; charset=utf-8",
        "csv" => "text/csv; charset=utf-8",
        _ => "application/octet-stream",
    }
}

fn handle(mut stream: TcpStream, dist: &Path) -> std::io::Result<()> {
    stream.set_read_timeout(Some(Duration::from_secs(10)))?;
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut request = String::new();
    reader.read_line(&mut request)?;
    let mut accept = String::new();
    loop {
        let mut line = String::new();
        if reader.read_line(&mut line)? == 0 || line == "\r\n" || line == "\n" {
            break;
        }
        if let Some((k, v)) = line.split_once(':') {
            if k.trim().eq_ignore_ascii_case("accept-encoding") {
                accept = v.trim().to_ascii_lowercase();
            }
        }
    }
    let takes = |enc: &str| {
        accept
            .split(',')
            .any(|e| e.split(';').next().map(str::trim) == Some(enc) && !e.contains("q=0"))
    };
    let mut parts = request.split_whitespace();
    let method = parts.next().unwrap_or("");
    let target = parts.next().unwrap_or("/");
    let path = target.split(['?', '#']).next().unwrap_or("/");
    let rel = path.trim_start_matches('/');
    let rel = if rel.is_empty() { "index.html" } else { rel };
    let safe = !rel.split('/').any(|c| c == ".." || c.is_empty());
    let file = dist.join(rel);
    // The precompressed file where the browser takes its encoding (Brotli first).
    let mut encoding = None;
    for enc in ["br", "gzip"] {
        let ext = if enc == "br" { "br" } else { "gz" };
        let mut name = file.clone().into_os_string();
        name.push(format!(".{ext}"));
        if encoding.is_none() && takes(enc) && safe && Path::new(&name).is_file() {
            encoding = Some((enc, PathBuf::from(name)));
        }
    }
    let read = match &encoding {
        Some((_, f)) => std::fs::read(f),
        None => std::fs::read(&file),
    };
    let (status, body, ctype) = match (method, safe, read) {
        ("GET" | "HEAD", true, Ok(b)) => ("200 OK", b, content_type(&file)),
        ("GET" | "HEAD", _, _) => ("404 Not Found", b"not found\n".to_vec(), "text/plain"),
        _ => (
            "405 Method Not Allowed",
            b"GET only\n".to_vec(),
            "text/plain",
        ),
    };
    let content_encoding = match (&encoding, status) {
        (Some((enc, _)), "200 OK") => format!("Content-Encoding: {enc}\r\n"),
        _ => String::new(),
    };
    write!(stream, "HTTP/1.1 {status}\r\nContent-Type: {ctype}\r\n{content_encoding}Vary: Accept-Encoding\r\nContent-Length: {}\r\nCache-Control: no-cache\r\nConnection: close\r\n\r\n", body.len())?;
    if method != "HEAD" {
        stream.write_all(&body)?;
    }
    stream.flush()
}
