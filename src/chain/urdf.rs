//! Serial arms from URDF files (`so3anim ik --urdf FILE [--base LINK] [--tip LINK]`).
//!
//! A URDF robot is a tree of links joined by joints; so3anim takes the path of joints from the
//! base link (default: the tree's root) to the tip link (default: the deepest link, the first in
//! file order on a tie) and turns it into a serial [`Chain`]:
//!
//! ```text
//! joint k: <origin xyz rpy>  ->  the previous bone = xyz (joint 0: T_0 = xyz), mount M_k = Rz(yaw) Ry(pitch) Rx(roll)
//!          <axis xyz>        ->  hinge (revolute, continuous) or prismatic axis in the mounted frame
//!          <limit lower upper> -> joint limits (revolute, prismatic; a continuous joint has none)
//! ```
//!
//! so that the tip link's frame is T = Origin_0 Motion_0(q_0) ... Origin_{m-1} Motion_{m-1}(q_{m-1}),
//! the product URDF defines (the child link's frame is the joint's frame after its motion), and
//! the last bone is zero: the end effector is the tip link's origin with its orientation. Fixed
//! joints stay in the chain with no degree of freedom, so their frames are drawn.
//!
//! Parsing is urdf-rs's; this module adds what a kinematic chain needs and says where a file
//! breaks it: not XML or not a `<robot>`, a size over [`MAX_URDF_BYTES`], duplicate names, a joint
//! naming a link the file lacks, a cycle or two roots, a missing base or tip link or a tip not
//! below the base, and on the chain's path a floating, planar or spherical joint, a mimic joint,
//! a zero axis, non-finite numbers or limits that are not a range. Messages name the file and the
//! line of the element. Meshes are ignored: no `package://` path is ever opened.

use std::collections::{HashMap, HashSet};
use std::path::Path;

use nalgebra::{Rotation3, Vector3};
use quick_xml::events::Event;

use crate::chain::model::{Chain, Configuration, JointKind, JointLimits, Segment, check_length_bound};
use crate::error::{Error, Result, quote_number, quote_vector};

/// The largest URDF file read (bytes): far above any real robot description (the KUKA iiwa's is
/// 6 kB; meshes live in separate files), and small enough that a wrong path to a huge file fails
/// at once instead of filling memory.
pub const MAX_URDF_BYTES: u64 = 16 * 1024 * 1024;

/// The farthest from 0 a revolute joint's limits may keep its start angle, in turns.
pub const MAX_REVOLUTE_START_TURNS: f64 = 1000.0;
/// The same bound in radians.
pub const MAX_REVOLUTE_START: f64 = MAX_REVOLUTE_START_TURNS * std::f64::consts::TAU;

/// The URDF joint types a chain can hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UrdfJointType {
    /// A hinge with limits.
    Revolute,
    /// A hinge without limits.
    Continuous,
    /// A slider with limits.
    Prismatic,
    /// No motion.
    Fixed,
}

impl UrdfJointType {
    /// The URDF name: revolute, continuous, prismatic or fixed.
    pub fn name(self) -> &'static str {
        match self {
            UrdfJointType::Revolute => "revolute",
            UrdfJointType::Continuous => "continuous",
            UrdfJointType::Prismatic => "prismatic",
            UrdfJointType::Fixed => "fixed",
        }
    }

    /// Whether the joint moves (has a degree of freedom).
    pub fn is_movable(self) -> bool {
        self != UrdfJointType::Fixed
    }
}

/// One joint of the chain as the file names it.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfJoint {
    /// The joint's `name`.
    pub name: String,
    /// Its `type`.
    pub joint_type: UrdfJointType,
    /// The parent link's name.
    pub parent: String,
    /// The child link's name.
    pub child: String,
    /// The line of its `<joint>` element.
    pub line: Option<usize>,
}

/// A serial arm read from a URDF file: the chain from the base link to the tip link.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfArm {
    /// The `<robot name>`.
    pub robot: String,
    /// Where it came from (the path as given), for messages and the manifest.
    pub origin: String,
    /// The link whose frame is the world frame.
    pub base_link: String,
    /// The link whose origin is the end effector.
    pub tip_link: String,
    /// The chain's joints base to tip, fixed ones included (joint k of [`UrdfArm::chain`]).
    pub joints: Vec<UrdfJoint>,
    /// The chain: one joint per entry of `joints`.
    pub chain: Chain,
    /// All joint values 0, clipped into the limits.
    pub start: Configuration,
}

impl UrdfArm {
    /// The names of the movable joints, base to tip (the order of the joint values).
    pub fn movable_joint_names(&self) -> Vec<&str> {
        self.joints
            .iter()
            .filter(|j| j.joint_type.is_movable())
            .map(|j| j.name.as_str())
            .collect()
    }
}

/// Reads `path` (at most [`MAX_URDF_BYTES`]) and takes the chain from `base` to `tip` (defaults:
/// the root and the deepest link).
pub fn read_urdf_file(path: &Path, base: Option<&str>, tip: Option<&str>) -> Result<UrdfArm> {
    let text = super::file::read_capped_text(
        path,
        "URDF file",
        MAX_URDF_BYTES,
        "a URDF describes links and joints (meshes are separate files), so this is not one; check the path",
    )?;
    let origin = path.display().to_string();
    parse_urdf(&text, &origin, base, tip)
}

/// Byte offsets of line starts, to turn a position into a line number.
struct Lines(Vec<usize>);

impl Lines {
    fn of(text: &str) -> Self {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        Lines(starts)
    }

    /// The 1-based line holding byte `offset`.
    fn line(&self, offset: usize) -> usize {
        self.0.partition_point(|&start| start <= offset)
    }
}

/// The lines of the `<link>` and `<joint>` elements directly under `<robot>`, by name, after
/// checking that the text is well-formed XML whose root element is `<robot>`.
struct ElementLines {
    links: HashMap<String, usize>,
    joints: HashMap<String, usize>,
}

fn scan_elements(text: &str, origin: &str) -> Result<ElementLines> {
    let lines = Lines::of(text);
    let mut reader = quick_xml::Reader::from_str(text);
    let mut depth = 0usize;
    let mut saw_root = false;
    let mut found = ElementLines {
        links: HashMap::new(),
        joints: HashMap::new(),
    };
    loop {
        let start = reader.buffer_position() as usize;
        let event = reader.read_event().map_err(|e| {
            Error::input(format!(
                "{origin} line {}: not well-formed XML ({e}); a URDF file is XML with a <robot> root element",
                lines.line(reader.error_position() as usize)
            ))
        })?;
        let (element, opens) = match &event {
            Event::Start(e) => (Some(e), true),
            Event::Empty(e) => (Some(e), false),
            Event::End(_) => {
                depth = depth.saturating_sub(1);
                (None, false)
            }
            Event::Eof => break,
            _ => (None, false),
        };
        if let Some(e) = element {
            let tag = String::from_utf8_lossy(e.name().as_ref()).into_owned();
            if depth == 0 {
                if saw_root {
                    return Err(Error::input(format!(
                        "{origin} line {}: a second root element <{tag}>; a URDF file has one <robot> element",
                        lines.line(start)
                    )));
                }
                if tag != "robot" {
                    return Err(Error::input(format!(
                        "{origin} line {}: the root element is <{tag}>, not <robot>: this is not a URDF file",
                        lines.line(start)
                    )));
                }
                saw_root = true;
            } else if depth == 1 && (tag == "link" || tag == "joint") {
                let name = e
                    .try_get_attribute("name")
                    .ok()
                    .flatten()
                    .and_then(|a| a.unescape_value().ok().map(|v| v.into_owned()));
                let line = lines.line(start);
                let Some(name) = name else {
                    return Err(Error::input(format!(
                        "{origin} line {line}: a <{tag}> without a name attribute; give every link and joint a name"
                    )));
                };
                let map = if tag == "link" {
                    &mut found.links
                } else {
                    &mut found.joints
                };
                if let Some(first) = map.insert(name.clone(), line) {
                    return Err(Error::input(format!(
                        "{origin} line {line}: a second {tag} named '{name}' (the first is on line {first}); names must \
                         be unique"
                    )));
                }
            }
            if opens {
                depth += 1;
            }
        }
    }
    if !saw_root {
        return Err(Error::input(format!(
            "{origin}: no <robot> element: this is not a URDF file (empty, or text without XML elements)"
        )));
    }
    Ok(found)
}

/// "line N" of a named element, or nothing.
fn at_line(line: Option<usize>) -> String {
    line.map_or_else(String::new, |l| format!(" line {l}"))
}

/// R = Rz(yaw) Ry(pitch) Rx(roll), URDF's fixed-axis roll-pitch-yaw.
pub fn rpy_rotation(rpy: [f64; 3]) -> Rotation3<f64> {
    let [roll, pitch, yaw] = rpy;
    Rotation3::from_axis_angle(&Vector3::z_axis(), yaw)
        * Rotation3::from_axis_angle(&Vector3::y_axis(), pitch)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), roll)
}

/// The robot's tree: which joint has each link as its child, and each link's child joints.
struct Tree<'a> {
    robot: &'a urdf_rs::Robot,
    lines: ElementLines,
    origin: &'a str,
    /// link name -> index of the joint whose child it is.
    parent_joint: HashMap<&'a str, usize>,
    /// link name -> indices of the joints whose parent it is, in file order.
    child_joints: HashMap<&'a str, Vec<usize>>,
}

impl<'a> Tree<'a> {
    fn joint_line(&self, j: usize) -> Option<usize> {
        self.lines.joints.get(&self.robot.joints[j].name).copied()
    }

    fn joint_error(&self, j: usize, message: impl std::fmt::Display) -> Error {
        Error::input(format!(
            "{}{}, joint '{}': {message}",
            self.origin,
            at_line(self.joint_line(j)),
            self.robot.joints[j].name
        ))
    }

    fn build(robot: &'a urdf_rs::Robot, lines: ElementLines, origin: &'a str) -> Result<Self> {
        let mut tree = Tree {
            robot,
            lines,
            origin,
            parent_joint: HashMap::new(),
            child_joints: HashMap::new(),
        };
        if robot.links.is_empty() {
            return Err(Error::input(format!(
                "{origin}: the robot has no <link>: a chain needs links joined by joints"
            )));
        }
        let links: HashSet<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
        for (j, joint) in robot.joints.iter().enumerate() {
            for (role, link) in [("parent", &joint.parent.link), ("child", &joint.child.link)] {
                if !links.contains(link.as_str()) {
                    return Err(tree.joint_error(
                        j,
                        format!("its {role} link '{link}' is not defined: add <link name=\"{link}\"/> or fix the name"),
                    ));
                }
            }
            if joint.parent.link == joint.child.link {
                return Err(tree.joint_error(
                    j,
                    format!("it joins link '{}' to itself, a cycle", joint.child.link),
                ));
            }
            if let Some(&other) = tree.parent_joint.get(joint.child.link.as_str()) {
                return Err(tree.joint_error(
                    j,
                    format!(
                        "link '{}' is already the child of joint '{}'{}: a URDF robot is a tree, each link has one \
                         parent joint",
                        joint.child.link,
                        robot.joints[other].name,
                        at_line(tree.joint_line(other))
                    ),
                ));
            }
            tree.parent_joint.insert(joint.child.link.as_str(), j);
            tree.child_joints
                .entry(joint.parent.link.as_str())
                .or_default()
                .push(j);
        }
        Ok(tree)
    }

    /// The one link that is no joint's child; errors for none (a cycle) or several.
    fn root(&self) -> Result<&'a str> {
        let roots: Vec<&str> = self
            .robot
            .links
            .iter()
            .map(|l| l.name.as_str())
            .filter(|l| !self.parent_joint.contains_key(l))
            .collect();
        match roots.as_slice() {
            [root] => Ok(root),
            [] => Err(Error::input(format!(
                "{}: every link is some joint's child, so the joints form a cycle: a URDF robot is a tree with one \
                 root link",
                self.origin
            ))),
            several => Err(Error::input(format!(
                "{}: {} root links ({}); a URDF robot is one tree: join them with a joint, or remove the strays",
                self.origin,
                several.len(),
                several
                    .iter()
                    .map(|l| format!("'{l}'{}", at_line(self.lines.links.get(*l).copied())))
                    .collect::<Vec<_>>()
                    .join(", ")
            ))),
        }
    }

    /// Depth of every link reachable from `from` (0 for `from`), and an error naming a link in a
    /// cycle if the root does not reach every link.
    fn depths(&self, from: &'a str) -> HashMap<&'a str, usize> {
        let mut depth = HashMap::from([(from, 0usize)]);
        let mut stack = vec![from];
        while let Some(link) = stack.pop() {
            let d = depth[link];
            for &j in self.child_joints.get(link).into_iter().flatten() {
                let child = self.robot.joints[j].child.link.as_str();
                if depth.insert(child, d + 1).is_none() {
                    stack.push(child);
                }
            }
        }
        depth
    }

    /// The joints from `base` down to `tip`, base first; an error if `tip` is not below `base`.
    fn path(&self, base: &str, tip: &str) -> Result<Vec<usize>> {
        let mut path = Vec::new();
        let mut link = tip;
        while link != base {
            let Some(&j) = self.parent_joint.get(link) else {
                return Err(Error::input(format!(
                    "{}: tip link '{tip}' is not below base link '{base}': give a --tip inside the base's subtree, or a \
                     --base above the tip",
                    self.origin
                )));
            };
            path.push(j);
            link = self.robot.joints[j].parent.link.as_str();
        }
        path.reverse();
        Ok(path)
    }

    /// The link named `link` (given as `option`), or an error listing the file's links.
    fn find_link(&self, link: &str, option: &str) -> Result<&'a str> {
        if let Some(found) = self.robot.links.iter().find(|l| l.name == link) {
            return Ok(found.name.as_str());
        }
        let mut names: Vec<&str> = self.robot.links.iter().map(|l| l.name.as_str()).collect();
        names.truncate(12);
        Err(Error::input(format!(
            "{}: {option} link '{link}' is not in the file; its links are {}{}",
            self.origin,
            names.join(", "),
            if self.robot.links.len() > names.len() {
                ", ..."
            } else {
                ""
            }
        )))
    }

    /// Checks joint `j` for what a chain needs and turns it into a segment (its bone still zero).
    fn segment(&self, j: usize) -> Result<(UrdfJointType, Segment)> {
        let joint = &self.robot.joints[j];
        if let Some(mimic) = &joint.mimic {
            return Err(self.joint_error(
                j,
                format!(
                    "it mimics joint '{}', and mimic joints are not supported: remove the <mimic> element (the joint \
                     then moves freely) or choose a --tip before it",
                    mimic.joint
                ),
            ));
        }
        let joint_type = match joint.joint_type {
            urdf_rs::JointType::Revolute => UrdfJointType::Revolute,
            urdf_rs::JointType::Continuous => UrdfJointType::Continuous,
            urdf_rs::JointType::Prismatic => UrdfJointType::Prismatic,
            urdf_rs::JointType::Fixed => UrdfJointType::Fixed,
            ref other => {
                return Err(self.joint_error(
                    j,
                    format!(
                        "its type {} is not supported in a chain: use revolute, continuous, prismatic or fixed joints",
                        format!("{other:?}").to_lowercase()
                    ),
                ));
            }
        };
        let finite = |v: &[f64; 3], what: &str| {
            if v.iter().all(|c| c.is_finite()) {
                Ok(())
            } else {
                Err(self.joint_error(
                    j,
                    format!("its {what} {} has a non-finite number", quote_vector(v)),
                ))
            }
        };
        finite(&joint.origin.xyz, "origin xyz")?;
        for &c in joint.origin.xyz.iter() {
            check_length_bound(c, "its origin xyz").map_err(|e| self.joint_error(j, e))?;
        }
        // The origin is the bone before the joint: its length is bounded too, not only its
        // coordinates (xyz = 1e12 0 1e12 is a bone of 1.41e12 m).
        let xyz = Vector3::from(*joint.origin.xyz);
        check_length_bound(xyz.norm(), "the length |xyz| of its origin")
            .map_err(|e| self.joint_error(j, e))?;
        finite(&joint.origin.rpy, "origin rpy")?;
        let axis = Vector3::from(*joint.axis.xyz);
        let kind = match joint_type {
            UrdfJointType::Revolute | UrdfJointType::Continuous => JointKind::hinge(axis),
            UrdfJointType::Prismatic => JointKind::prismatic(axis),
            UrdfJointType::Fixed => Ok(JointKind::Fixed),
        }
        .map_err(|_| {
            self.joint_error(
                j,
                format!(
                    "its axis {} is zero or not finite: a {} joint needs a direction, e.g. <axis xyz=\"0 0 1\"/>",
                    quote_vector(&*joint.axis.xyz),
                    joint_type.name()
                ),
            )
        })?;
        let limits = match joint_type {
            UrdfJointType::Revolute | UrdfJointType::Prismatic => {
                let (lower, upper) = (joint.limit.lower, joint.limit.upper);
                if lower == 0.0 && upper == 0.0 {
                    return Err(self.joint_error(
                        j,
                        format!(
                            "it is {} with limits [0, 0] (or no <limit> element), so it cannot move: give \
                             <limit lower=\"..\" upper=\"..\" effort=\"..\" velocity=\"..\"/>, or make it {}",
                            joint_type.name(),
                            if joint_type == UrdfJointType::Revolute {
                                "continuous or fixed"
                            } else {
                                "fixed"
                            }
                        ),
                    ));
                }
                if joint_type == UrdfJointType::Prismatic {
                    // The start displacement is 0 moved into the limits: a finite end beyond
                    // MAX_LENGTH would put it there (infinite ends leave it at 0).
                    for end in [lower, upper].into_iter().filter(|e| e.is_finite()) {
                        check_length_bound(end, "its limit").map_err(|e| self.joint_error(j, e))?;
                    }
                }
                if joint_type == UrdfJointType::Revolute {
                    // The start angle is 0 moved into the limits: an end on the far side of 0
                    // beyond MAX_REVOLUTE_START would start the joint at an angle that has no
                    // digits left modulo a turn (1e300 rad overflows Rodrigues' formula).
                    let start = if lower > 0.0 {
                        lower
                    } else if upper < 0.0 {
                        upper
                    } else {
                        0.0
                    };
                    if start.abs() > MAX_REVOLUTE_START {
                        return Err(self.joint_error(
                            j,
                            format!(
                                "its limits [{}, {}] keep it {} rad from 0, beyond {} turns: give the \
                                 limits modulo a full turn (2 pi rad)",
                                quote_number(lower),
                                quote_number(upper),
                                quote_number(start),
                                MAX_REVOLUTE_START_TURNS
                            ),
                        ));
                    }
                }
                Some(JointLimits::new(lower, upper).map_err(|_| {
                    self.joint_error(
                        j,
                        format!(
                            "its limits lower = {lower}, upper = {upper} are not a range: give lower <= upper"
                        ),
                    )
                })?)
            }
            UrdfJointType::Continuous | UrdfJointType::Fixed => None,
        };
        Ok((
            joint_type,
            Segment {
                kind,
                limits,
                mount: rpy_rotation(*joint.origin.rpy),
                bone: Vector3::zeros(),
            },
        ))
    }
}

/// Parses URDF text (`origin` names it in messages) and takes the chain from `base` to `tip`
/// (defaults: the root and the deepest link).
pub fn parse_urdf(text: &str, origin: &str, base: Option<&str>, tip: Option<&str>) -> Result<UrdfArm> {
    let lines = scan_elements(text, origin)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| {
        Error::input(format!(
            "{origin}: not a valid URDF robot: {}",
            e.to_string().trim_end()
        ))
    })?;
    let tree = Tree::build(&robot, lines, origin)?;
    let root = tree.root()?;
    let reached = tree.depths(root);
    if let Some(stray) = robot
        .links
        .iter()
        .find(|l| !reached.contains_key(l.name.as_str()))
    {
        return Err(Error::input(format!(
            "{origin}{}: link '{}' is not connected to the root '{root}': its joints form a cycle; a URDF robot is a tree",
            at_line(tree.lines.links.get(&stray.name).copied()),
            stray.name
        )));
    }
    let base = match base {
        Some(b) => tree.find_link(b, "--base")?,
        None => root,
    };
    let tip = match tip {
        Some(t) => tree.find_link(t, "--tip")?,
        None => {
            let depth = tree.depths(base);
            robot
                .links
                .iter()
                .map(|l| l.name.as_str())
                .filter(|l| depth.contains_key(l))
                .fold(
                    (base, 0),
                    |best, l| if depth[l] > best.1 { (l, depth[l]) } else { best },
                )
                .0
        }
    };
    if tip == base {
        return Err(Error::input(format!(
            "{origin}: base and tip are both link '{base}', so the chain has no joint: give a --tip below the base"
        )));
    }
    let path = tree.path(base, tip)?;
    let mut joints = Vec::with_capacity(path.len());
    let mut segments: Vec<Segment> = Vec::with_capacity(path.len());
    let mut base_translation = Vector3::zeros();
    for (k, &j) in path.iter().enumerate() {
        let (joint_type, segment) = tree.segment(j)?;
        let xyz = Vector3::from(*robot.joints[j].origin.xyz);
        match segments.last_mut() {
            Some(previous) => previous.bone = xyz,
            None => base_translation = xyz,
        }
        debug_assert_eq!(k, segments.len());
        segments.push(segment);
        let joint = &robot.joints[j];
        joints.push(UrdfJoint {
            name: joint.name.clone(),
            joint_type,
            parent: joint.parent.link.clone(),
            child: joint.child.link.clone(),
            line: tree.joint_line(j),
        });
    }
    let chain =
        Chain::serial(base_translation, segments).map_err(|e| Error::input(format!("{origin}: {e}")))?;
    let start = chain.rest_configuration();
    Ok(UrdfArm {
        robot: robot.name.clone(),
        origin: origin.to_string(),
        base_link: base.to_string(),
        tip_link: tip.to_string(),
        joints,
        chain,
        start,
    })
}
