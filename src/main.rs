//! The `so3anim` binary: parse the arguments, run the job, map errors to exit codes
//! (0 success, 1 a comparison or check failed, 2 bad input or environment; 130 / 143 when
//! stopped by SIGINT / SIGTERM, after removing the unfinished run's files).

use clap::Parser;
use so3anim::cli::Task;

/// mimalloc rather than the system's malloc: the IK benchmarks and the animations allocate and
/// free many small vectors (a solution's configurations, poses and trace), where glibc's free
/// lists cost several times mimalloc's (`bench ik --urdf` on the Puma 560: about 3.5 % of the time
/// per solve).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() {
    // Mesa's Vulkan loader prints "XDG_RUNTIME_DIR is invalid or not set" on headless machines
    // where it is unset; it only looks for a display there, so point it at the temp dir. Safe:
    // nothing else runs yet (no threads), and only an unset variable is filled in.
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir()) };
    }
    // A panic is a bug in so3anim, never the user's fault: say so in one line, no backtrace.
    std::panic::set_hook(Box::new(|info| {
        eprintln!("so3anim: internal error ({info}); please report it with the command line that caused it");
    }));
    // After the environment is set (the handler's thread starts here): SIGINT and SIGTERM remove
    // the unfinished run's staging folder before the process exits (output::interrupt).
    if let Err(e) = so3anim::output::interrupt::install() {
        eprintln!("so3anim: {e}; an interrupted run may leave temporary files for the next run to sweep");
    }
    let cli = match so3anim::cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => e.exit(), // --help/--version exit 0, usage errors exit 2
    };
    // `bench` is the last module: it may use every other, so it runs from here, not from `app`.
    let result = cli.into_task().and_then(|task| match task {
        Task::Job(job) => so3anim::app::run(job),
        Task::Bench(job) => so3anim::bench::run(&job),
    });
    if let Err(e) = result {
        eprintln!("so3anim: {e}");
        std::process::exit(e.exit_code());
    }
}
