//! Chains from small TOML files (`so3anim ik --chain FILE`).
//!
//! ```toml
//! # bone lengths in metres, base to tip (required)
//! bones = [1.0, 0.8, 0.6]
//! # one joint kind per bone (optional, default all "ball"); a hinge names its axis in the
//! # parent frame
//! joints = ["ball", { hinge = [0.0, 0.0, 1.0] }, "ball"]
//! # bone lengths free (prismatic joints)? (optional, default false)
//! extensible_bones = false
//!
//! [base]                          # optional
//! translation = [0.0, 0.0, 0.0]   # T_0, metres (default the origin)
//! movable = false                 # T_0 free? (default false)
//!
//! [start]                         # optional, default the rest pose
//! # one per joint: an angle-axis vector (radians) or, for a hinge, the angle theta alone
//! rotations = [[0.0, 0.0, 0.3], 0.5, [0.0, 0.0, 0.0]]
//! lengths = [1.0, 0.8, 0.6]       # default `bones`
//! translation = [0.0, 0.0, 0.0]   # default base.translation
//! ```
//!
//! Unknown keys, wrong types and impossible values are rejected with [`Error::Input`] naming the
//! file, the line and the field.

use std::path::Path;

use nalgebra::Vector3;
use serde::Deserialize;
use toml::Spanned;

use crate::chain::model::{Chain, Configuration, JointKind, check_length_bound};
use crate::error::{Error, Result, quote_number, quote_vector};

/// A chain read from a file, with its start configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainFile {
    /// The chain: bones, joint kinds, which parameters are free.
    pub chain: Chain,
    /// The start configuration (the rest pose unless the file has a `[start]` table).
    pub start: Configuration,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ChainToml {
    bones: Spanned<Vec<Spanned<f64>>>,
    #[serde(default)]
    joints: Option<Spanned<Vec<Spanned<JointToml>>>>,
    #[serde(default)]
    extensible_bones: bool,
    #[serde(default)]
    base: Option<BaseToml>,
    #[serde(default)]
    start: Option<StartToml>,
}

#[derive(Deserialize)]
#[serde(rename_all = "lowercase")]
enum JointToml {
    Ball,
    Hinge([f64; 3]),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BaseToml {
    #[serde(default)]
    translation: Option<Spanned<[f64; 3]>>,
    #[serde(default)]
    movable: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StartToml {
    #[serde(default)]
    rotations: Option<Spanned<Vec<Spanned<RotationToml>>>>,
    #[serde(default)]
    lengths: Option<Spanned<Vec<Spanned<f64>>>>,
    #[serde(default)]
    translation: Option<Spanned<[f64; 3]>>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum RotationToml {
    AngleAxis([f64; 3]),
    Angle(f64),
}

/// Where in the text a span starts, as "line N".
struct Locator<'a> {
    origin: &'a str,
    text: &'a str,
}

impl Locator<'_> {
    fn line(&self, span: std::ops::Range<usize>) -> usize {
        let end = span.start.min(self.text.len());
        self.text.as_bytes()[..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1
    }

    /// An input error "ORIGIN line N, FIELD: MESSAGE".
    fn error(&self, span: std::ops::Range<usize>, field: &str, message: impl std::fmt::Display) -> Error {
        Error::input(format!(
            "{} line {}, {field}: {message}",
            self.origin,
            self.line(span)
        ))
    }
}

fn lengths_of(values: &[Spanned<f64>], field: &str, at: &Locator<'_>) -> Result<Vec<f64>> {
    values
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let v = *l.get_ref();
            if v.is_finite() && v > 0.0 {
                check_length_bound(v, "length")
                    .map_err(|e| at.error(l.span(), &format!("{field}[{i}]"), e))?;
                Ok(v)
            } else {
                Err(at.error(
                    l.span(),
                    &format!("{field}[{i}]"),
                    format!(
                        "length {} is not a positive finite number of metres",
                        quote_number(v)
                    ),
                ))
            }
        })
        .collect()
}

fn finite_vector(value: &Spanned<[f64; 3]>, field: &str, at: &Locator<'_>) -> Result<Vector3<f64>> {
    let v = Vector3::from(*value.get_ref());
    if v.iter().all(|c| c.is_finite()) {
        for &c in v.iter() {
            check_length_bound(c, "a coordinate").map_err(|e| at.error(value.span(), field, e))?;
        }
        Ok(v)
    } else {
        Err(at.error(
            value.span(),
            field,
            format!("{} has a non-finite component", quote_vector(v.iter())),
        ))
    }
}

/// Parses a chain file's text; `origin` (usually the path) prefixes every error message.
pub fn parse_chain_toml(text: &str, origin: &str) -> Result<ChainFile> {
    let parsed: ChainToml =
        toml::from_str(text).map_err(|e| Error::input(format!("{origin}: {}", e.to_string().trim_end())))?;
    let at = Locator { origin, text };
    if parsed.bones.get_ref().is_empty() {
        return Err(at.error(
            parsed.bones.span(),
            "bones",
            "no bones: give at least one length, e.g. [1.0, 0.8]",
        ));
    }
    let bones = lengths_of(parsed.bones.get_ref(), "bones", &at)?;
    let n = bones.len();
    let mut chain = Chain::new(&bones)?.with_extensible_bones(parsed.extensible_bones);
    if let Some(joints) = &parsed.joints {
        if joints.get_ref().len() != n {
            return Err(at.error(
                joints.span(),
                "joints",
                format!(
                    "{} joint kinds for {n} bones: give one per bone",
                    joints.get_ref().len()
                ),
            ));
        }
        let kinds = joints
            .get_ref()
            .iter()
            .enumerate()
            .map(|(i, joint)| match joint.get_ref() {
                JointToml::Ball => Ok(JointKind::Ball),
                JointToml::Hinge(axis) => JointKind::hinge(Vector3::from(*axis))
                    .map_err(|e| at.error(joint.span(), &format!("joints[{i}]"), e)),
            })
            .collect::<Result<Vec<_>>>()?;
        chain = chain.with_joints(kinds)?;
    }
    if let Some(base) = &parsed.base {
        if let Some(t) = &base.translation {
            chain = chain.with_base_translation(finite_vector(t, "base.translation", &at)?)?;
        }
        chain = chain.with_movable_base(base.movable);
    }
    let mut start = chain.rest_configuration();
    if let Some(table) = &parsed.start {
        if let Some(rotations) = &table.rotations {
            if rotations.get_ref().len() != n {
                return Err(at.error(
                    rotations.span(),
                    "start.rotations",
                    format!(
                        "{} rotations for {n} joints: give one per joint",
                        rotations.get_ref().len()
                    ),
                ));
            }
            for (i, (rotation, joint)) in rotations.get_ref().iter().zip(chain.joints()).enumerate() {
                let field = format!("start.rotations[{i}]");
                let w = match (rotation.get_ref(), joint) {
                    (RotationToml::AngleAxis(w), _) => Vector3::from(*w),
                    (RotationToml::Angle(theta), JointKind::Hinge { axis }) => axis.into_inner() * *theta,
                    (RotationToml::Angle(_), _) => {
                        return Err(at.error(
                            rotation.span(),
                            &field,
                            "joint is a ball joint: give an angle-axis vector [x, y, z] in radians",
                        ));
                    }
                };
                start.joint_rotations[i] = w;
                let mut single = chain.rest_configuration();
                single.joint_rotations[i] = w;
                chain
                    .check_configuration(&single)
                    .map_err(|e| at.error(rotation.span(), &field, e))?;
            }
        }
        if let Some(lengths) = &table.lengths {
            if lengths.get_ref().len() != n {
                return Err(at.error(
                    lengths.span(),
                    "start.lengths",
                    format!(
                        "{} lengths for {n} bones: give one per bone",
                        lengths.get_ref().len()
                    ),
                ));
            }
            start.bone_lengths = lengths_of(lengths.get_ref(), "start.lengths", &at)?;
        }
        if let Some(t) = &table.translation {
            start.base_translation = finite_vector(t, "start.translation", &at)?;
        }
    }
    chain.check_configuration(&start)?;
    Ok(ChainFile { chain, start })
}

/// The largest chain file read, in bytes (1 MiB): a chain of thousands of bones with comments
/// fits many times over, and a wrong path such as `/dev/zero` or a disk image is refused after
/// reading this much instead of filling the memory.
pub const MAX_CHAIN_FILE_BYTES: u64 = 1 << 20;

/// The text of the input file `path` (`what` names it in errors, e.g. "chain file"), read up to
/// `max_bytes`. A longer file (by its size on disk when it has one, else by reading through a
/// `take`, so that an endless file such as a device or a pipe costs at most `max_bytes` + 1 bytes
/// of memory) is an [`Error::Input`] "WHAT PATH is larger than SIZE: `too_big_hint`"; so are a
/// file that is not UTF-8 text and one that cannot be read.
pub fn read_capped_text(path: &Path, what: &str, max_bytes: u64, too_big_hint: &str) -> Result<String> {
    use std::io::Read;
    let cannot = |e: std::io::Error| Error::input(format!("cannot read {what} {}: {e}", path.display()));
    let too_big = || {
        let size = if max_bytes.is_multiple_of(1 << 20) {
            format!("{} MiB", max_bytes >> 20)
        } else {
            format!("{} KiB", max_bytes >> 10)
        };
        Error::input(format!(
            "{what} {} is larger than {size}: {too_big_hint}",
            path.display()
        ))
    };
    let file = std::fs::File::open(path).map_err(cannot)?;
    if file.metadata().is_ok_and(|m| m.len() > max_bytes) {
        return Err(too_big());
    }
    let mut bytes = Vec::new();
    file.take(max_bytes + 1).read_to_end(&mut bytes).map_err(cannot)?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_big());
    }
    String::from_utf8(bytes).map_err(|e| {
        Error::input(format!(
            "{what} {} is not UTF-8 text (invalid byte at offset {}); check the path",
            path.display(),
            e.utf8_error().valid_up_to()
        ))
    })
}

/// Reads and parses a chain file (at most [`MAX_CHAIN_FILE_BYTES`]); an unreadable file is an
/// [`Error::Input`] naming the path.
pub fn read_chain_file(path: &Path) -> Result<ChainFile> {
    let text = read_capped_text(
        path,
        "chain file",
        MAX_CHAIN_FILE_BYTES,
        "a chain file lists a few bones and joints, so this is not one; check the path",
    )?;
    parse_chain_toml(&text, &path.display().to_string())
}
