//! The text every `--help` ends with (clap's `after_help`): what the options do together, and
//! two or three example commands that run as written from the repository's root. A test
//! (`every_help_example_is_a_valid_command` in tests/cli_errors.rs) parses every line that starts
//! with `so3anim ` under "Examples:" and runs the animations among them with `--data-only`.

/// `so3anim --help`.
pub const TOP_LEVEL: &str = "\
ROT is one of: euler:A,B,G (degrees, R = Rx(A) Ry(B) Rz(G)), rotvec:WX,WY,WZ (radians), \
axis-angle:X,Y,Z,DEG, quat:W,X,Y,Z, matrix:R00,R01,...,R22 (row-major).
With no command, renders the default gallery into ./out; the options above are the gallery's.
`so3anim COMMAND --help` gives each command's options and examples.

Examples:
  so3anim
  so3anim --size 1920x1080 --out slides
  so3anim interp --from euler:120,20,60 --to euler:-100,-30,-120";

/// `so3anim interp --help`.
pub const INTERP: &str = "\
Every panel shows one method's path R(l) on the sphere, in sync, with its angular speed, its \
distance from SLERP's path and its lag behind SLERP plotted against l. --views adds the shared \
views: ball (every path as log R(l) in the angle-axis ball, |w| <= pi, opposite surface points \
identified) and quaternion (the unit quaternions q and -q of every path on S^3, stereographically \
projected); the default is sphere,ball.

Examples:
  so3anim interp --from euler:120,20,60 --to euler:-100,-30,-120
  so3anim interp --from quat:1,0,0,0 --to axis-angle:1,1,0,170 --methods slerp,nlerp --views sphere,quaternion --size 1080x1080
  so3anim interp --from euler:10,20,30 --to euler:150,-60,120 --frames 12 --size 640x360 --out /tmp/e2e";

/// `so3anim winding --help`.
pub const WINDING: &str = "\
Examples:
  so3anim winding --from euler:0,0,0 --to euler:0,0,120 --turns 2
  so3anim winding --from euler:0,0,0 --to axis-angle:1,1,1,90 --turns 0 --frames 60 --views ball,quaternion
  so3anim winding --from rotvec:0,0,0.5 --to rotvec:0,0,2 --turns 3 --size 1080x1920";

/// `so3anim mean --help`.
pub const MEAN: &str = "\
Frames: split 2:3:3:2 between the closed-form means (held), Manton's Karcher iterations, \
Weiszfeld's median iterations and every mean at once (held). An iteration stage shows one \
iterate per frame when there are enough frames, else the early steps one by one and the tail \
faster. With --sweep, frame i shows noise level MAXDEG * i / (frames - 1) (one frame: MAXDEG).

Examples:
  so3anim mean --truth euler:30,-20,45 --samples 40 --noise 12 --outliers 6 --seed 7
  so3anim mean --truth euler:30,-20,45 --sweep 40 --methods matrix,karcher,median
  so3anim mean --truth quat:1,0,0,0 --samples 1000 --noise 30 --data-only";

/// `so3anim metrics --help`.
pub const METRICS: &str = "\
Prints d(R1, R2) in every metric on stdout. The image (one frame unless --frames is given) \
shows each metric's distance from R1 over a slice of the angle-axis ball, and each metric along \
exp(t n), n the axis of R1, for t from 0 to 360 degrees; with --frames N a cursor moves along t.

Examples:
  so3anim metrics --from axis-angle:1,0,0,150 --to axis-angle:-1,0,0,150
  so3anim metrics --from euler:0,0,0 --to euler:90,0,0 --plane yz --frames 60
  so3anim metrics --from quat:1,0,0,0 --to quat:0,1,0,0 --data-only";

/// `so3anim ik --help`.
pub const IK: &str = "\
Examples:
  so3anim ik --target 1.2,0.9,0.7 --solver all --substeps 3
  so3anim ik --target-path circle:1.0,0.0,0.8,0.6,48 --solver dls --substeps 2
  so3anim ik --target 1.2,0.9,0.7 --start euler:0,0,150/euler:0,120,0/euler:90,0,60 --solver newton --jacobian exact,lecture --max-iters 60";

/// `so3anim gimbal --help`.
pub const GIMBAL: &str = "\
The Euler angles go linearly from --from to --to as typed, (1 - l) e1 + l e2, with \
R = Rx(alpha) Ry(beta) Rz(gamma). A ROT that is not euler: is converted to its canonical triple \
(alpha, gamma in [-180, 180], beta in [-90, 90], gamma = 0 at the lock). Gimbal lock is \
beta = +-90 deg: pass through it exactly by putting it on a frame, e.g. beta from 0 to 180 \
with an odd --frames.

Examples:
  so3anim gimbal --from euler:0,0,90 --to euler:90,180,0 --frames 91
  so3anim gimbal --from euler:170,20,0 --to euler:-170,60,30 --size 1080x1080
  so3anim gimbal --from euler:0,0,0 --to quat:0.7071,0,0.7071,0 --frames 30 --data-only";

/// `so3anim se3 --help`.
pub const SE3: &str = "\
POSE is ROT@X,Y,Z: a rotation (any ROT form) and the position of the body's origin. Both paths \
start at --from (default: the identity at the origin) and end at --to, and turn the body alike; \
the lecture's moves its origin on a straight line, the screw's on a helix about the screw axis. \
With --compose XI1 XI2 (twists WX,WY,WZ,TX,TY,TZ, w in radians, the lecture's [e^w^ t; 0 1]) it \
shows e^XI1 e^XI2 p beside e^XI2 e^XI1 p: the first twist from the world, then the second in \
the first's frame; the two orders end apart unless the twists commute.

Examples:
  so3anim se3 --to axis-angle:0,0,1,150@1,0.6,0.8
  so3anim se3 --from euler:0,30,0@0,0,1 --to axis-angle:1,1,0,120@1.5,-0.5,0.4 --size 1080x1080
  so3anim se3 --compose 0,0,1.5708,1,0,0 1.5708,0,0,0.6,0,0 --point 0.6,0.3,0.2";

/// `so3anim jacobian --help`.
pub const JACOBIAN: &str = "\
Joint K's angle-axis vector grows from 0 to 0.95 pi along --axis while the other joints keep \
their --start rotations. Three views side by side: the lecture's Jacobian (d e^w / d theta = \
(d w^) e^w, which drops the SO(3) left Jacobian), the exact one and central differences of \
forward kinematics; each draws 0.4 x every column dp/d theta as an arrow from the end effector, \
in its joint's colour, and the manipulability ellipsoid {J u : |u| <= 0.4} from the singular \
values. The plot: the lecture's relative error ||J_lecture - J_exact||_F / ||J_exact||_F (joint \
K's columns and the whole Jacobian), 0 at w = 0. The manifest has every Jacobian (3 x n, \
row-major, columns as its `columns` list). With --null-space: a self-motion from --start: each \
step moves the parameters along (I - J+ J) v (v: joint K turning about --axis), then corrects \
back onto the tip's start with Gauss-Newton steps; the plot shows the drift before and the \
residual after the corrections.

Examples:
  so3anim jacobian --bones 1.0,0.8,0.6 --joint 1 --axis 0,0.6,0.8
  so3anim jacobian --null-space --start euler:0,0,0/euler:0,0,60/euler:0,-40,0 --joint 1
  so3anim jacobian --bones 1,1,0.5,0.5 --start euler:0,0,30/euler:0,0,0/euler:0,40,0/euler:0,0,0 --joint 2 --axis 1,1,0 --size 1080x1080";

/// `so3anim gallery --help`.
pub const GALLERY: &str = "\
Writes one folder per example under --out: interp, winding, ik, mean, mean_sweep, metrics, gimbal, se3, se3_compose, jacobian, jacobian_null_space.

Examples:
  so3anim gallery
  so3anim gallery --size 1920x1080 --out slides
  so3anim gallery --data-only --out /tmp/gallery";

/// `so3anim compare --help`.
pub const COMPARE: &str = "\
A pixel differs when any of its R, G, B, A channels differs by more than --max-channel-delta; \
the images match when their sizes agree, at most --max-differing-fraction of the pixels differ \
and, if --flip-mean is given, the mean FLIP error (perceptual, 0 = identical, 1 = opposite) is \
at most that. With --block N every measure is taken on the averages of NxN-pixel blocks. The \
report gives every measure and the 99th percentile of FLIP.

Examples:
  so3anim compare tests/golden/interp_640x360.png /tmp/e2e/frame_0005.png --diff /tmp/e2e/diff.png
  so3anim compare tests/golden/mean_640x360.png out/mean/frame_0000.png --block 4 --max-differing-fraction 0.01
  so3anim compare tests/golden/interp_640x360.png /tmp/e2e/frame_0005.png --max-channel-delta 2 --flip-mean 0.01";

/// `so3anim bench --help`.
pub const BENCH: &str = "\
Examples:
  so3anim bench render --peer /tmp/so3peers/bin/python --peer-dir ../shared/peers
  so3anim bench render --msaa 4 --size 1920x1080 --frames 60
  so3anim bench ik --frames 500";
