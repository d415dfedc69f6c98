//! `gangway-codegen`: regenerate `generated/`, check it, or print the generator's statistics.
//!
//! ```text
//! cargo run -p gangway-codegen -- stats      # operation counts per generated function
//! cargo run -p gangway-codegen -- generate   # write generated/ (what `cargo build` does)
//! cargo run -p gangway-codegen -- check      # fail when generated/ is stale
//! ```
//!
//! `--root DIR` runs on another project tree (its `models/` and `generated/`).

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// What `--help` prints.
const HELP: &str = "\
gangway-codegen: the generator of generated/ from models/*.toml

Usage: gangway-codegen [COMMAND] [--root DIR]

Commands:
  stats      operation counts per generated function (the default)
  generate   write generated/ (what `cargo build` does)
  check      fail when generated/ is stale

Options:
  --root DIR  run on another project tree (its models/ and generated/)
  -h, --help  print this help
";

fn main() -> ExitCode {
    let arguments: Vec<String> = std::env::args().skip(1).collect();
    if arguments.iter().any(|a| a == "--help" || a == "-h" || a == "help") {
        print!("{HELP}");
        return ExitCode::SUCCESS;
    }
    let command = arguments.first().cloned().unwrap_or_else(|| "stats".to_owned());
    // `--root DIR` points at another project tree (its models/ and generated/).
    let root = match arguments.iter().position(|a| a == "--root") {
        Some(k) => match arguments.get(k + 1) {
            Some(dir) => PathBuf::from(dir),
            None => {
                eprintln!("error: --root needs a directory");
                return ExitCode::FAILURE;
            }
        },
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(".."),
    };
    let root = root.canonicalize().unwrap_or(root);
    let started = Instant::now();
    let modules = match gangway_codegen::generate_all(&root, &root.join("models")) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let elapsed = started.elapsed();
    let files = gangway_codegen::generated_files(&modules);
    match command.as_str() {
        "stats" => {
            print_statistics(&modules, elapsed.as_secs_f64());
            ExitCode::SUCCESS
        }
        "generate" => match gangway_codegen::write_if_changed(&root.join("generated"), &files) {
            Ok(changed) => {
                println!("{} file(s) changed: {}", changed.len(), changed.join(", "));
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        },
        "check" => match gangway_codegen::check_fresh(&root.join("generated"), &files) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        },
        other => {
            eprintln!("error: unknown command `{other}`: use stats, generate or check");
            ExitCode::FAILURE
        }
    }
}

/// The operation counts of every generated function, as the README's Markdown table.
fn print_statistics(modules: &[gangway_codegen::GeneratedModule], seconds: f64) {
    println!("Generated {} modules in {seconds:.3} s.\n", modules.len());
    println!("| module | function | adds | muls | divs | calls | total | expanded | ratio |");
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|");
    for m in modules {
        for f in &m.statistics {
            let (e, x) = (f.emitted, f.expanded);
            let ratio = x.total() as f64 / e.total().max(1) as f64;
            println!("| {} | {} | {} | {} | {} | {} | {} | {} | {ratio:.1}× |", m.module, f.name, e.adds, e.muls, e.divs, e.calls, e.total(), x.total());
        }
        let p = m.per_parameter_set;
        println!("| {} | *per parameter set* | {} | {} | {} | {} | {} | | |", m.module, p.adds, p.muls, p.divs, p.calls, p.total());
    }
}
