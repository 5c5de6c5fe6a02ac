//! The `tessera` command: parse the command line, run the command (each
//! lives in `tessera::cli`), print what it made and set the exit code:
//! 0 done (or clean), 1 with violations or disagreement, 2 on bad input,
//! 3 when an outside tool (OpenSCAD) or a printer host fails.

use std::io::IsTerminal;
use std::process::ExitCode;

use clap::Parser;

use tessera::cli::flags::{Cli, Cmd};
use tessera::cli::{self, Outcome};
use tessera::error::Error;

// the slicer's stages allocate many small paths from several threads at
// once, where glibc's allocator spends a fifth of the time
#[global_allocator]
static ALLOC: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn run(command: Option<Cmd>) -> Result<Outcome, Error> {
    match command {
        None if std::io::stdin().is_terminal() && std::io::stdout().is_terminal() => {
            cli::show::editor_default()
        }
        None => cli::show::default_preview(),
        Some(Cmd::Edit(a)) => cli::show::edit(a),
        Some(Cmd::Preview(a)) => cli::show::preview(a),
        Some(Cmd::Info(a)) => cli::show::info(a),
        Some(Cmd::Profiles(a)) => cli::show::profiles(a),
        Some(Cmd::Fabric(a)) => cli::write::fabric(a),
        Some(Cmd::Check(a)) => cli::check::check(a),
        Some(Cmd::Crosscheck(a)) => cli::check::crosscheck(a),
        Some(Cmd::Export(a)) => cli::write::export(a),
        Some(Cmd::Render(a)) => cli::write::render(a),
        Some(Cmd::Fmt(a)) => cli::write::fmt(a),
        Some(Cmd::New(a)) => cli::write::new(a),
        Some(Cmd::Sweep(a)) => cli::sweep::sweep(a),
        Some(Cmd::Slice(a)) => cli::slice::slice(a),
        Some(Cmd::Layers(a)) => cli::slice::layers(a),
        Some(Cmd::Hosts(a)) => cli::host::hosts(a),
        Some(Cmd::Upload(a)) => cli::host::upload(a),
    }
}

/// No transparent huge pages for this process: the allocator asks for
/// them (`MADV_HUGEPAGE`), and the kernel then zeroes 2 MiB for each
/// first touch. A slice of the 4 × 4 swirl spent 0.39 s of its 0.48 s
/// doing that when the kernel had no zeroed huge pages at hand.
fn no_huge_pages() {
    #[cfg(target_os = "linux")]
    // SAFETY: PR_SET_THP_DISABLE takes plain integers and touches no memory
    // of ours; it only sets a flag on the process (Linux 3.15 and later;
    // an older kernel returns an error, which changes nothing)
    unsafe {
        libc::prctl(libc::PR_SET_THP_DISABLE, 1, 0, 0, 0);
    }
}

fn main() -> ExitCode {
    no_huge_pages();
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => return ExitCode::from(cli::usage_error(e)),
    };
    match run(cli.command) {
        Ok(done) => {
            done.print();
            ExitCode::from(done.code)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
