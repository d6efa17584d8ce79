//! Command-line arguments -> validated jobs. Raw clap structs stay in this module; what leaves
//! it ([`Task`]: a [`Job`] or a [`BenchJob`]) has every value checked, so the rest of the crate
//! never re-validates input.

//!
//! | file | content |
//! |------|---------|
//! | [`help`] | the examples every command's `--help` ends with |
//! | [`values`] | parsers of argument values: ROT, WxH, method lists |
//! | [`compare`] | `so3anim compare`: image comparison arguments -> [`compare::CompareJob`] |
//! | [`gimbal`] | `so3anim gimbal` arguments -> [`gimbal::GimbalJob`] |
//! | [`ik`] | `so3anim ik` arguments -> [`ik::IkJob`] |
//! | [`ik_arm`] | `so3anim ik`'s URDF arm and pose-target arguments |
//! | [`se3`] | `so3anim se3` arguments -> [`se3::Se3Job`] |
//! | [`jacobian`] | `so3anim jacobian` arguments -> [`jacobian::JacobianJob`] |
//! | [`mean`] | the `mean` and `metrics` subcommands' arguments and jobs |
//! | [`still`] | `--still V1,V2,...` and `--still-size`: the still figure's request |
//! | [`media`] | the media options of every animation: `--video`, `--fps`, `--no-frames` |
//! | [`look`] | `--theme light|dark` and `--background opaque|transparent` |

pub mod compare;
pub mod gimbal;
pub mod help;
pub mod ik;
pub mod ik_arm;
pub mod jacobian;
pub mod look;
pub mod mean;
pub mod media;
pub mod se3;
pub mod still;
pub mod values;

use crate::draw::interp::View;
use crate::so3::interp::Method;
use crate::{Error, Result};
use clap::{Args, Parser, Subcommand};
use nalgebra::Rotation3;
use std::path::PathBuf;
use values::{Rot, parse_methods, parse_rot, parse_size, parse_views};

#[derive(Parser, Debug)]
#[command(
    name = "so3anim",
    version,
    about = "Headless animations of rotations and kinematic chains, as PNG frame sequences",
    // The options here are the bare gallery's (`so3anim --size 1920x1080`); a command takes
    // its own after its name, so `so3anim --size 1x1 compare a.png b.png` is refused.
    args_conflicts_with_subcommands = true,
    after_help = help::TOP_LEVEL
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    #[command(flatten)]
    pub common: CommonArgs,
}

// Options every rendering command takes (after its name), and the bare gallery. Counts are
// parsed as signed numbers so that `--frames -1` reaches the range check and its message instead
// of clap's "unexpected argument '-1'". (Plain comments: clap would show a doc comment here as
// the top-level help's description.)
#[derive(Args, Debug, Clone, Default)]
pub struct CommonArgs {
    /// Number of frames to render (default depends on the command).
    #[arg(long, allow_negative_numbers = true)]
    pub frames: Option<i64>,
    /// Image size as WIDTHxHEIGHT, e.g. 1280x720.
    #[arg(long, default_value = "1280x720", allow_hyphen_values = true)]
    pub size: String,
    /// Output folder (default: out/COMMAND).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Compute and write manifest.json only; open no GPU.
    #[arg(long)]
    pub data_only: bool,
    /// No progress bar or summary on stderr.
    #[arg(long)]
    pub quiet: bool,
    /// Pick the GPU adapter whose name contains this (case-insensitive); also SO3ANIM_ADAPTER.
    #[arg(long)]
    pub adapter: Option<String>,
    /// Multisample antialiasing of the whole frame: 1 = none, 4 = every pixel 4x (default: the
    /// whole frame 4x on a GPU; on a CPU adapter such as lavapipe one sample with the 3D edges
    /// given their 4x-MSAA colours by an edge pass, the overlay self-antialiased: manifest
    /// `render.antialiasing` says which).
    #[arg(long, allow_negative_numbers = true)]
    pub msaa: Option<i64>,
    /// Text size as a factor of the house size, from 0.5 to 3 (e.g. 1.5 for the back rows of a
    /// lecture hall); the layout makes room for it.
    #[arg(long, allow_negative_numbers = true, allow_hyphen_values = true)]
    pub font_scale: Option<String>,
    #[command(flatten)]
    pub media: media::MediaArgs,
    #[command(flatten)]
    pub still: still::StillArgs,
    #[command(flatten)]
    pub look: look::LookArgs,
}

// One value per process, parsed once: the size of its largest variant (ik's arguments) does not
// matter, so nothing is boxed.
#[allow(clippy::large_enum_variant)]
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Compare interpolation methods between two rotations, one panel per method.
    #[command(after_help = help::INTERP)]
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
        /// Comma-separated views: sphere (a panel per method), ball (the angle-axis ball),
        /// quaternion (the double cover on S^3).
        #[arg(long, default_value = "sphere,ball")]
        views: String,
        /// Accept a `matrix:` ROT that is not orthogonal by projecting it onto SO(3).
        #[arg(long)]
        project: bool,
        #[command(flatten)]
        common: CommonArgs,
    },
    /// The geodesic from R1 that passes N times through R2 and R1 before ending in R2.
    #[command(after_help = help::WINDING)]
    Winding {
        /// The start rotation R1, a ROT.
        #[arg(long)]
        from: String,
        /// The end rotation R2, a ROT.
        #[arg(long)]
        to: String,
        /// Extra passes n, 0 to 20: the path turns theta + 2 pi n about the geodesic axis (0 is SLERP).
        #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
        turns: i64,
        /// Comma-separated views: sphere (a panel per method), ball (the angle-axis ball),
        /// quaternion (the double cover on S^3).
        #[arg(long, default_value = "sphere,ball")]
        views: String,
        /// Accept a `matrix:` ROT that is not orthogonal by projecting it onto SO(3).
        #[arg(long)]
        project: bool,
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Average N noisy estimates of a rotation by every method; animate the Karcher mean's and
    /// the median's iterations.
    #[command(after_help = help::MEAN)]
    Mean {
        #[command(flatten)]
        args: mean::MeanArgs,
        #[command(flatten)]
        common: CommonArgs,
    },
    /// The four distances between two rotations, with heat maps over the angle-axis ball.
    #[command(after_help = help::METRICS)]
    Metrics {
        #[command(flatten)]
        args: mean::MetricsArgs,
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Animate an IK descent: one frame per iteration (plus --substeps in-between frames), one
    /// panel per solver with --solver all; --frames is the total (default: every iteration + a hold).
    #[command(after_help = help::IK)]
    Ik {
        #[command(flatten)]
        args: ik::IkArgs,
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Euler angles and gimbal lock: three nested gimbal rings along a linear path of Euler
    /// angles as typed, the Euler-rate map's singular values, the lost degree of freedom at
    /// beta = +-90 deg and the (0, 2 pi) topology.
    #[command(after_help = help::GIMBAL)]
    Gimbal {
        #[command(flatten)]
        args: gimbal::GimbalArgs,
        #[command(flatten)]
        common: CommonArgs,
    },
    /// A rigid motion from one pose to another along the lecture's twist path
    /// T1 [e^(l w^) l t; 0 1] and along the true SE(3) geodesic T1 exp(l log(T1^-1 T2)) (a screw
    /// motion), in sync, with the screw axis, its pitch and the distance between the paths.
    #[command(after_help = help::SE3)]
    Se3 {
        #[command(flatten)]
        args: se3::Se3Args,
        #[command(flatten)]
        common: CommonArgs,
    },
    /// The FK Jacobian's columns as velocity arrows at the end effector, with the manipulability
    /// ellipsoid: the lecture's, the exact and a numeric Jacobian side by side as joint K's
    /// angle-axis vector grows from 0 towards pi, and the lecture's relative error.
    #[command(after_help = help::JACOBIAN)]
    Jacobian {
        #[command(flatten)]
        args: jacobian::JacobianArgs,
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Render the default gallery (the same as no command).
    #[command(after_help = help::GALLERY)]
    Gallery {
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Compare two images under a tolerance (golden-image checks): exit 0 within it, 1 outside,
    /// 2 when an input cannot be read.
    Compare(compare::CompareArgs),
    /// Measure speed: `render` (fps, against the matplotlib peer), `mean` (Karcher and median of
    /// 1,000 rotations), `ik` (every solver on 200 targets, against the ikpy peer; with --urdf,
    /// 200 target poses of a real arm against the ikpy URDF peer).
    #[command(after_help = help::BENCH)]
    Bench {
        #[arg(value_enum)]
        what: BenchTarget,
        /// `bench ik` only: a URDF arm (root to deepest link) whose pose IK is measured.
        #[arg(long)]
        urdf: Option<PathBuf>,
        /// The peer's Python (`../shared/peers/setup.sh` prints it): runs the peer in the same run.
        #[arg(long)]
        peer: Option<PathBuf>,
        /// Folder of the peer scripts.
        #[arg(long, default_value = "../shared/peers")]
        peer_dir: PathBuf,
        /// Frames (render, default 120), rotations (mean, default 1000) or targets (ik, default 200).
        #[arg(long, allow_negative_numbers = true)]
        frames: Option<i64>,
        /// Where the render benchmark writes its frames (default out/bench).
        #[arg(long)]
        out: Option<PathBuf>,
        /// `bench render` only: the image size as WIDTHxHEIGHT (default 1280x720, the peer's).
        #[arg(long, allow_hyphen_values = true)]
        size: Option<String>,
        /// `bench render` only: MSAA of the whole frame, 1 (none) or 4 (default: the renderer's
        /// choice for the adapter, on a CPU adapter the edge pass).
        #[arg(long, allow_negative_numbers = true)]
        msaa: Option<i64>,
        /// Pick the GPU adapter whose name contains this (case-insensitive); also SO3ANIM_ADAPTER.
        #[arg(long)]
        adapter: Option<String>,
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
    /// `bench ik --urdf`: the arm's URDF file.
    pub urdf: Option<PathBuf>,
    /// `bench render`: the image size (1280x720 unless `--size`).
    pub width: u32,
    pub height: u32,
    /// `bench render --msaa`: the samples asked for; `None` lets the renderer choose.
    pub msaa: Option<u32>,
}

/// Where and how an animation is written.
#[derive(Clone, Debug, Default, PartialEq)]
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
    /// `--font-scale`: text size as a factor of the house size; `None` is 1 ([`OutputOptions::font_scale`]).
    pub font_scale: Option<f32>,
    /// `--video`, `--fps`, `--no-frames`.
    pub media: media::MediaOptions,
    /// `--still V1,V2,...` and `--still-size`.
    pub still: Option<still::StillRequest>,
    /// `--theme` and `--background`.
    pub look: crate::draw::theme::Look,
}

impl Job {
    /// The job's output options; `None` for `compare`, which draws nothing.
    pub fn output(&self) -> Option<&OutputOptions> {
        match self {
            Job::Gallery(out) => Some(out),
            Job::Interp(job) | Job::Winding { job, .. } => Some(&job.output),
            Job::Mean(job) => Some(&job.output),
            Job::Metrics(job) => Some(&job.output),
            Job::Compare(_) => None,
            Job::Ik(job) => Some(&job.output),
            Job::Gimbal(job) => Some(&job.output),
            Job::Se3(job) => Some(&job.output),
            Job::Jacobian(job) => Some(&job.output),
        }
    }
}

impl OutputOptions {
    /// The text size factor (`--font-scale`, 1 when not given).
    pub fn font_scale(&self) -> f32 {
        self.font_scale.unwrap_or(1.0)
    }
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
    /// The views drawn, in order ([`View::DEFAULT`] unless `--views` is given).
    pub views: Vec<View>,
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
    Winding {
        job: InterpJob,
        turns: u32,
    },
    Mean(mean::MeanJob),
    Metrics(mean::MetricsJob),
    Compare(compare::CompareJob),
    /// Boxed: a pose target and a URDF arm's labels make it far larger than the other jobs.
    Ik(Box<ik::IkJob>),
    Gimbal(gimbal::GimbalJob),
    Se3(se3::Se3Job),
    Jacobian(jacobian::JacobianJob),
}

/// Default frame count of an animation when `--frames` is not given.
pub const DEFAULT_FRAMES: usize = 90;

/// The most frames `--frames` accepts.
pub const MAX_FRAMES: usize = 100_000;

impl Cli {
    /// Checks every value and turns the arguments into a [`Task`].
    pub fn into_task(self) -> Result<Task> {
        let job = match self.command {
            None => {
                self.common.still.refuse("the gallery")?;
                Ok(Job::Gallery(output_options(&self.common, "out")?))
            }
            Some(Command::Gallery { common }) => {
                common.still.refuse("the gallery")?;
                Ok(Job::Gallery(output_options(&common, "out")?))
            }
            Some(Command::Compare(args)) => Ok(Job::Compare(args.into_job()?)),
            Some(Command::Interp {
                from,
                to,
                methods,
                views,
                project,
                common,
            }) => {
                let (from, to) = parse_ends(&from, &to, project)?;
                let methods = parse_methods(&methods)?;
                if methods.contains(&Method::Euler) {
                    check_typed_euler("--from", &from)?;
                    check_typed_euler("--to", &to)?;
                }
                Ok(Job::Interp(InterpJob {
                    from: from.rotation,
                    to: to.rotation,
                    typed_euler_deg: [from.euler_deg, to.euler_deg],
                    methods,
                    views: parse_views(&views)?,
                    output: output_options(&common, "out/interp")?,
                }))
            }
            Some(Command::Bench {
                what,
                urdf,
                peer,
                peer_dir,
                frames,
                out,
                size,
                msaa,
                adapter,
            }) => {
                if urdf.is_some() && what != BenchTarget::Ik {
                    return Err(Error::input(
                        "--urdf belongs to `so3anim bench ik`: it measures pose IK on that arm",
                    ));
                }
                if what != BenchTarget::Render
                    && let Some(option) = [(size.is_some(), "--size"), (msaa.is_some(), "--msaa")]
                        .into_iter()
                        .find_map(|(given, name)| given.then_some(name))
                {
                    return Err(Error::input(format!(
                        "{option} belongs to `so3anim bench render`: it sets the rendered frames"
                    )));
                }
                let (width, height) = parse_size(size.as_deref().unwrap_or("1280x720"))?;
                let count = match frames {
                    None => match what {
                        BenchTarget::Render => 120,
                        BenchTarget::Mean => 1000,
                        BenchTarget::Ik => 200,
                    },
                    Some(n) => count_in_range(
                        "--frames",
                        n,
                        1,
                        MAX_FRAMES,
                        "benchmark frames, rotations or targets",
                    )?,
                };
                return Ok(Task::Bench(BenchJob {
                    what,
                    count,
                    scratch: out.unwrap_or_else(|| PathBuf::from("out/bench")),
                    adapter: adapter.or_else(|| std::env::var("SO3ANIM_ADAPTER").ok()),
                    peer: peer.map(|p| (p, peer_dir)),
                    urdf,
                    width,
                    height,
                    msaa: parse_msaa(msaa)?,
                }));
            }
            Some(Command::Ik { args, common }) => {
                let frames = common
                    .frames
                    .map(|n| count_in_range("--frames", n, 1, MAX_FRAMES, "a frame count"))
                    .transpose()?;
                Ok(Job::Ik(Box::new(
                    args.into_job(output_options(&common, "out/ik")?, frames)?,
                )))
            }
            Some(Command::Winding {
                from,
                to,
                turns,
                views,
                project,
                common,
            }) => {
                let turns = u32::try_from(count_in_range("--turns", turns, 0, 20, "extra passes")?)
                    .expect("at most 20");
                let (from, to) = parse_ends(&from, &to, project)?;
                let job = InterpJob {
                    from: from.rotation,
                    to: to.rotation,
                    typed_euler_deg: [from.euler_deg, to.euler_deg],
                    methods: vec![Method::Slerp, Method::Winding { turns }],
                    views: parse_views(&views)?,
                    output: output_options(&common, "out/winding")?,
                };
                Ok(Job::Winding { job, turns })
            }
            Some(Command::Mean { args, common }) => {
                Ok(Job::Mean(args.into_job(output_options(&common, "out/mean")?)?))
            }
            Some(Command::Gimbal { args, common }) => {
                common.still.refuse("gimbal")?;
                Ok(Job::Gimbal(
                    args.into_job(output_options(&common, "out/gimbal")?)?,
                ))
            }
            Some(Command::Se3 { args, common }) => {
                common.still.refuse("se3")?;
                Ok(Job::Se3(args.into_job(output_options(&common, "out/se3")?)?))
            }
            Some(Command::Jacobian { args, common }) => {
                common.still.refuse("jacobian")?;
                Ok(Job::Jacobian(
                    args.into_job(output_options(&common, "out/jacobian")?)?,
                ))
            }
            Some(Command::Metrics { args, common }) => {
                common.still.refuse("metrics")?;
                Ok(Job::Metrics(args.into_job(
                    output_options(&common, "out/metrics")?,
                    common.frames.is_some(),
                )?))
            }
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

/// `value` as a count, or [`Error::Input`] "`flag` VALUE: give WHAT from LOW to HIGH" when it is
/// outside [low, high]. Counts arrive as i64 so that a negative one gets this message.
pub fn count_in_range(flag: &str, value: i64, low: usize, high: usize, what: &str) -> Result<usize> {
    match usize::try_from(value) {
        Ok(n) if (low..=high).contains(&n) => Ok(n),
        _ => Err(Error::input(format!(
            "{flag} {value}: give {what} from {low} to {high}"
        ))),
    }
}

/// The largest typed Euler angle the Euler interpolation accepts, degrees (ten turns): it turns
/// through the angles as typed, so euler:0,0,1e300 would spin 1e300 degrees.
pub const MAX_TYPED_EULER_DEG: f64 = 3600.0;

/// Refuses a typed Euler angle beyond [`MAX_TYPED_EULER_DEG`] with how to fix it.
fn check_typed_euler(flag: &str, rot: &Rot) -> Result<()> {
    match rot.euler_deg {
        Some(angles) if angles.iter().any(|a| a.abs() > MAX_TYPED_EULER_DEG) => Err(Error::input(format!(
            "{flag} euler:{},{},{}: the Euler interpolation turns through the angles as typed; give each \
             within ±{MAX_TYPED_EULER_DEG} degrees (ten turns), or the rotation as axis-angle:, quat: or \
             matrix: to interpolate its canonical angles",
            crate::error::quote_number(angles[0]),
            crate::error::quote_number(angles[1]),
            crate::error::quote_number(angles[2])
        ))),
        _ => Ok(()),
    }
}

fn flag_error(flag: &str, e: Error) -> Error {
    Error::input(format!("{flag}: {e}"))
}

fn output_options(common: &CommonArgs, default_dir: &str) -> Result<OutputOptions> {
    let frames = match common.frames {
        None => DEFAULT_FRAMES,
        Some(n) => count_in_range("--frames", n, 1, MAX_FRAMES, "a frame count")?,
    };
    let (width, height) = parse_size(&common.size)?;
    let media = media::media_options(&common.media, common.data_only)?;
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
        msaa: parse_msaa(common.msaa)?,
        font_scale: parse_font_scale(common.font_scale.as_deref())?,
        look: common.look.look(&media)?,
        media,
        still: common.still.request()?,
    })
}

/// `--font-scale K`: a finite factor in [`FONT_SCALE_RANGE`](crate::draw::text::FONT_SCALE_RANGE),
/// or `None` when not given.
fn parse_font_scale(value: Option<&str>) -> Result<Option<f32>> {
    let Some(text) = value else { return Ok(None) };
    let (lo, hi) = crate::draw::text::FONT_SCALE_RANGE;
    match text.trim().parse::<f32>() {
        Ok(k) if k.is_finite() && (lo..=hi).contains(&k) => Ok(Some(k)),
        _ => Err(Error::input(format!(
            "--font-scale {text}: give a factor from {lo} to {hi} (1 is the house size; 1.5 reads \
             from the back of a lecture hall)"
        ))),
    }
}

/// `--msaa N`: 1 or 4 samples, or `None` when not given.
fn parse_msaa(msaa: Option<i64>) -> Result<Option<u32>> {
    match msaa {
        None => Ok(None),
        Some(n @ (1 | 4)) => Ok(Some(n as u32)),
        Some(n) => Err(Error::input(format!("--msaa {n}: give 1 or 4 samples"))),
    }
}
