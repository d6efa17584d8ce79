//! Command-line arguments -> validated jobs. Raw clap structs stay in this module; what leaves
//! it ([`Task`]: a [`Job`] or a [`BenchJob`]) has every value checked, so the rest of the crate
//! never re-validates input.

//!
//! | file | content |
//! |------|---------|
//! | [`values`] | parsers of argument values: ROT, WxH, method lists |
//! | [`compare`] | `so3anim compare`: image comparison arguments -> [`compare::CompareJob`] |
//! | [`ik`] | `so3anim ik` arguments -> [`ik::IkJob`] |
//! | [`mean`] | the `mean` and `metrics` subcommands' arguments and jobs |

pub mod compare;
pub mod ik;
pub mod mean;
pub mod values;

use crate::so3::interp::Method;
use crate::{Error, Result};
use clap::{Args, Parser, Subcommand};
use nalgebra::Rotation3;
use std::path::PathBuf;
use values::{Rot, parse_methods, parse_rot, parse_size};

#[derive(Parser, Debug)]
#[command(
    name = "so3anim",
    version,
    about = "Headless animations of rotations and kinematic chains, as PNG frame sequences",
    after_help = "ROT is one of: euler:A,B,G (degrees, R = Rx(A) Ry(B) Rz(G)), rotvec:WX,WY,WZ (radians), \
                  axis-angle:X,Y,Z,DEG, quat:W,X,Y,Z, matrix:R00,R01,...,R22 (row-major).\n\
                  With no command, renders the default gallery into ./out."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    #[command(flatten)]
    pub common: CommonArgs,
}

/// Options every rendering command takes.
#[derive(Args, Debug, Clone)]
pub struct CommonArgs {
    /// Number of frames to render (default depends on the command).
    #[arg(long, global = true)]
    pub frames: Option<usize>,
    /// Image size as WIDTHxHEIGHT, e.g. 1280x720.
    #[arg(long, global = true, default_value = "1280x720")]
    pub size: String,
    /// Output folder (default: out/COMMAND).
    #[arg(long, global = true)]
    pub out: Option<PathBuf>,
    /// Compute and write manifest.json only; open no GPU.
    #[arg(long, global = true)]
    pub data_only: bool,
    /// No progress bar or summary on stderr.
    #[arg(long, global = true)]
    pub quiet: bool,
    /// Pick the GPU adapter whose name contains this (case-insensitive); also SO3ANIM_ADAPTER.
    #[arg(long, global = true)]
    pub adapter: Option<String>,
    /// Multisample antialiasing samples, 1 or 4 (default: 4 on a GPU, 1 on a CPU adapter such
    /// as lavapipe, where 4 costs about three times the frame time).
    #[arg(long, global = true)]
    pub msaa: Option<u32>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Compare interpolation methods between two rotations, one panel per method.
    Interp {
        /// The start rotation R1 (l = 0), a ROT.
        #[arg(long)]
        from: String,
        /// The end rotation R2 (l = 1), a ROT.
        #[arg(long)]
        to: String,
        /// Comma-separated subset of slerp,quat-slerp,euler,axis-angle,matrix,nlerp.
        #[arg(long, default_value = "slerp,euler,axis-angle,matrix,nlerp")]
        methods: String,
        /// Accept a `matrix:` ROT that is not orthogonal by projecting it onto SO(3).
        #[arg(long)]
        project: bool,
    },
    /// The geodesic from R1 that passes N times through R2 and R1 before ending in R2.
    Winding {
        /// The start rotation R1, a ROT.
        #[arg(long)]
        from: String,
        /// The end rotation R2, a ROT.
        #[arg(long)]
        to: String,
        /// Extra passes n: the path turns theta + 2 pi n about the geodesic axis (0 is SLERP).
        #[arg(long, default_value_t = 1)]
        turns: u32,
        /// Accept a `matrix:` ROT that is not orthogonal by projecting it onto SO(3).
        #[arg(long)]
        project: bool,
    },
    /// Average N noisy estimates of a rotation by every method; animate the Karcher mean's and
    /// the median's iterations.
    Mean(mean::MeanArgs),
    /// The four distances between two rotations, with heat maps over the angle-axis ball.
    Metrics(mean::MetricsArgs),
    /// Animate an IK descent: one frame per iteration (plus --substeps in-between frames), one
    /// panel per solver with --solver all; --frames is the total (default: every iteration + a hold).
    Ik(ik::IkArgs),
    /// Render the default gallery (the same as no command).
    Gallery,
    /// Compare two images under a tolerance (golden-image checks): exit 0 within it, 1 outside,
    /// 2 when an input cannot be read.
    Compare(compare::CompareArgs),
    /// Measure speed: `render` (fps, against the matplotlib peer), `mean` (Karcher and median of
    /// 1,000 rotations), `ik` (every solver on 200 targets, against the ikpy peer).
    Bench {
        #[arg(value_enum)]
        what: BenchTarget,
        /// The peer's Python (`../shared/peers/setup.sh` prints it): runs the peer in the same run.
        #[arg(long)]
        peer: Option<PathBuf>,
        /// Folder of the peer scripts.
        #[arg(long, default_value = "../shared/peers")]
        peer_dir: PathBuf,
    },
}

/// What `so3anim bench` measures.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum BenchTarget {
    Render,
    Mean,
    Ik,
}

/// A validated benchmark run.
#[derive(Clone, Debug, PartialEq)]
pub struct BenchJob {
    pub what: BenchTarget,
    /// Frames (render), samples (mean) or targets (ik).
    pub count: usize,
    /// Where the render benchmark writes its frames.
    pub scratch: PathBuf,
    pub adapter: Option<String>,
    /// The peer's Python and the folder of its scripts.
    pub peer: Option<(PathBuf, PathBuf)>,
}

/// Where and how an animation is written.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputOptions {
    pub dir: PathBuf,
    pub frames: usize,
    pub width: u32,
    pub height: u32,
    pub data_only: bool,
    pub quiet: bool,
    pub adapter: Option<String>,
    /// MSAA samples asked for; `None` lets the renderer choose.
    pub msaa: Option<u32>,
}

/// An interpolation comparison (also the winding animation: methods slerp and
/// [`Method::Winding`] with its turns).
#[derive(Clone, Debug, PartialEq)]
pub struct InterpJob {
    pub from: Rotation3<f64>,
    pub to: Rotation3<f64>,
    /// The Euler angles (degrees) of `from` and `to` as typed, for ends given as `euler:`; the
    /// Euler method interpolates those exactly (the canonical triple for the other ends).
    pub typed_euler_deg: [Option<[f64; 3]>; 2],
    pub methods: Vec<Method>,
    pub output: OutputOptions,
}

/// A validated command line: a job for `app`, or a benchmark for `bench` (the last module, which
/// `main` runs itself so that `app` never calls into it).
// One value per process, moved once: its size does not matter, so `Job` is not boxed.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum Task {
    Job(Job),
    Bench(BenchJob),
}

/// A validated command that makes or compares images.
#[derive(Clone, Debug, PartialEq)]
pub enum Job {
    Gallery(OutputOptions),
    Interp(InterpJob),
    Winding { job: InterpJob, turns: u32 },
    Mean(mean::MeanJob),
    Metrics(mean::MetricsJob),
    Compare(compare::CompareJob),
    Ik(ik::IkJob),
}

/// Default frame count of an animation when `--frames` is not given.
pub const DEFAULT_FRAMES: usize = 90;

impl Cli {
    /// Checks every value and turns the arguments into a [`Task`].
    pub fn into_task(self) -> Result<Task> {
        let common = self.common;
        let output = |default_dir: &str| output_options(&common, default_dir);
        let job = match self.command {
            None | Some(Command::Gallery) => Ok(Job::Gallery(output("out")?)),
            Some(Command::Compare(args)) => Ok(Job::Compare(args.into_job()?)),
            Some(Command::Interp {
                from,
                to,
                methods,
                project,
            }) => {
                let (from, to) = parse_ends(&from, &to, project)?;
                Ok(Job::Interp(InterpJob {
                    from: from.rotation,
                    to: to.rotation,
                    typed_euler_deg: [from.euler_deg, to.euler_deg],
                    methods: parse_methods(&methods)?,
                    output: output("out/interp")?,
                }))
            }
            Some(Command::Bench { what, peer, peer_dir }) => {
                let out = output("out/bench")?;
                let count = common.frames.unwrap_or(match what {
                    BenchTarget::Render => 120,
                    BenchTarget::Mean => 1000,
                    BenchTarget::Ik => 200,
                });
                return Ok(Task::Bench(BenchJob {
                    what,
                    count,
                    scratch: out.dir,
                    adapter: out.adapter,
                    peer: peer.map(|p| (p, peer_dir)),
                }));
            }
            Some(Command::Ik(args)) => Ok(Job::Ik(args.into_job(output("out/ik")?, common.frames)?)),
            Some(Command::Winding {
                from,
                to,
                turns,
                project,
            }) => {
                if turns > 20 {
                    return Err(Error::input(format!(
                        "--turns {turns} is more than 20 passes; a viewer cannot follow that many (use 0 to 20)"
                    )));
                }
                let (from, to) = parse_ends(&from, &to, project)?;
                let job = InterpJob {
                    from: from.rotation,
                    to: to.rotation,
                    typed_euler_deg: [from.euler_deg, to.euler_deg],
                    methods: vec![Method::Slerp, Method::Winding { turns }],
                    output: output("out/winding")?,
                };
                Ok(Job::Winding { job, turns })
            }
            Some(Command::Mean(args)) => Ok(Job::Mean(args.into_job(output("out/mean")?)?)),
            Some(Command::Metrics(args)) => Ok(Job::Metrics(
                args.into_job(output("out/metrics")?, common.frames.is_some())?,
            )),
        };
        job.map(Task::Job)
    }
}

/// The `--from` and `--to` ROTs of interp and winding.
fn parse_ends(from: &str, to: &str, project: bool) -> Result<(Rot, Rot)> {
    Ok((
        parse_rot(from, project).map_err(|e| flag_error("--from", e))?,
        parse_rot(to, project).map_err(|e| flag_error("--to", e))?,
    ))
}

fn flag_error(flag: &str, e: Error) -> Error {
    Error::input(format!("{flag}: {e}"))
}

fn output_options(common: &CommonArgs, default_dir: &str) -> Result<OutputOptions> {
    let frames = common.frames.unwrap_or(DEFAULT_FRAMES);
    if frames == 0 || frames > 100_000 {
        return Err(Error::input(format!(
            "--frames {frames}: give a frame count from 1 to 100000"
        )));
    }
    let (width, height) = parse_size(&common.size)?;
    Ok(OutputOptions {
        dir: common.out.clone().unwrap_or_else(|| PathBuf::from(default_dir)),
        frames,
        width,
        height,
        data_only: common.data_only,
        quiet: common.quiet,
        adapter: common
            .adapter
            .clone()
            .or_else(|| std::env::var("SO3ANIM_ADAPTER").ok()),
        msaa: match common.msaa {
            None | Some(1) | Some(4) => common.msaa,
            Some(n) => return Err(Error::input(format!("--msaa {n}: give 1 or 4 samples"))),
        },
    })
}
