//! The player's numbers: a table with one row per frame, read from the manifest (as JSON, so that
//! every mode's manifest works without the player knowing its type).
//!
//! Rules, in order (each documented in the README's player section):
//! 1. **Frame columns**: when `manifest.frames` is an array with one object per frame, every leaf
//!    of entry i is a value of row i, keyed by its path (`angular_speed.slerp`,
//!    `residuals.newton`, `ball.slerp.0`): numbers (and `null`, "no value here", e.g. a speed at a
//!    jump) make numeric columns, strings and booleans text columns, a short array of numbers
//!    (at most [`MAX_VECTOR`] long: a point of the angle-axis ball, a quaternion, Euler angles,
//!    singular values) one numeric column per component. Matrices (arrays of arrays) and lists of
//!    records are left out: the manifest has them. `index` is the frame number itself.
//! 2. **Iterates**: an entry with `stage: S` and `iteration: k` (the `mean` mode) also gets the
//!    numeric fields of `manifest.S_iterations[k]`, keyed `FIELD.S` (`error_deg.karcher`).
//! 3. **Per-frame lists**: a top-level array of numbers with one per frame
//!    (`frame_sweep_angles` of `metrics`) is a column of its own.
//! 4. **Run numbers**: the top-level numbers, strings and booleans, and those one level down
//!    (`errors_deg.karcher`, `distances.geodesic`), hold for every frame; shown apart.
//!
//! A column's `group` is its path without the last part (the quantity: `angular_speed`) and its
//! `member` the last part (the method: `slerp`); the plot draws a group's members together, each in
//! its display colour ([`crate::draw::identity`]) when the member names a method, mean, solver or
//! metric.

use crate::chain::SolverKind;
use crate::draw::Color;
use crate::draw::identity::Identified;
use crate::so3::average::MeanMethod;
use crate::so3::interp::Method;
use crate::so3::metrics::Metric;
use serde::Serialize;
use serde_json::{Map, Value};
use std::str::FromStr;

/// The longest array of numbers shown component by component (a quaternion has 4).
pub const MAX_VECTOR: usize = 4;

/// A numeric column: one value per frame (`None` where the frame has none).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NumberColumn {
    pub key: String,
    pub group: String,
    pub member: String,
    /// `#rrggbb`, the member's line in the plot: the display colour of the method, mean, solver
    /// or metric it names; for a component of a vector (member `0`, `1`, ...) the axis colours,
    /// x red, y green, z blue (a quaternion's w first, grey); otherwise greys.
    pub color: String,
    /// `#rrggbb` beside the key in the table: the display colour of the first part of the key
    /// that names a method, mean, solver or metric (`ball.slerp.0` has SLERP's), if any.
    pub swatch: Option<String>,
    pub values: Vec<Option<f64>>,
}

/// A text column: one string per frame (`None` where the frame has none).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TextColumn {
    pub key: String,
    pub values: Vec<Option<String>>,
}

/// A number or word that holds for the whole run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunValue {
    pub key: String,
    pub value: Value,
}

/// Everything the player shows besides the images.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Table {
    /// The plot's horizontal axis: `lambda` where every frame has one, else `frame`.
    pub x_label: String,
    pub x: Vec<f64>,
    pub numbers: Vec<NumberColumn>,
    pub texts: Vec<TextColumn>,
    pub run: Vec<RunValue>,
}

/// The rows being collected: columns in the order their keys first appear.
struct Builder {
    rows: usize,
    numbers: Vec<(String, Vec<Option<f64>>)>,
    texts: Vec<(String, Vec<Option<String>>)>,
}

/// The column `key` of `columns` (`rows` long), added empty when it is new.
fn column<'a, T: Clone>(
    columns: &'a mut Vec<(String, Vec<Option<T>>)>,
    key: &str,
    rows: usize,
) -> &'a mut Vec<Option<T>> {
    let i = match columns.iter().position(|(k, _)| k == key) {
        Some(i) => i,
        None => {
            columns.push((key.to_owned(), vec![None; rows]));
            columns.len() - 1
        }
    };
    &mut columns[i].1
}

impl Builder {
    fn number(&mut self, key: &str, row: usize, value: Option<f64>) {
        column(&mut self.numbers, key, self.rows)[row] = value;
    }

    fn text(&mut self, key: &str, row: usize, value: String) {
        column(&mut self.texts, key, self.rows)[row] = Some(value);
    }

    /// Rule 1 for `value` at `path` of row `row`.
    fn leaf(&mut self, path: &str, row: usize, value: &Value) {
        match value {
            Value::Null => self.number(path, row, None),
            Value::Number(n) => self.number(path, row, n.as_f64()),
            Value::Bool(b) => self.text(path, row, b.to_string()),
            Value::String(s) => self.text(path, row, s.clone()),
            Value::Array(items) if is_short_vector(items) => {
                for (i, item) in items.iter().enumerate() {
                    self.number(&format!("{path}.{i}"), row, item.as_f64());
                }
            }
            Value::Array(_) => {} // matrices and lists of records: the manifest has them
            Value::Object(map) => {
                for (key, item) in map {
                    self.leaf(&join(path, key), row, item);
                }
            }
        }
    }
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_owned()
    } else {
        format!("{path}.{key}")
    }
}

fn is_short_vector(items: &[Value]) -> bool {
    !items.is_empty() && items.len() <= MAX_VECTOR && items.iter().all(Value::is_number)
}

/// The table of `manifest` for an animation of `frame_count` frames (see the module docs).
pub fn build(manifest: &Value, frame_count: usize) -> Table {
    let empty = Map::new();
    let top = manifest.as_object().unwrap_or(&empty);
    let mut builder = Builder {
        rows: frame_count,
        numbers: Vec::new(),
        texts: Vec::new(),
    };
    if let Some(frames) = top.get("frames").and_then(Value::as_array)
        && frames.len() == frame_count
    {
        for (row, entry) in frames.iter().enumerate() {
            let Some(entry) = entry.as_object() else { continue };
            for (key, value) in entry.iter().filter(|(k, _)| k.as_str() != "index") {
                builder.leaf(key, row, value);
            }
            add_iterate(&mut builder, top, entry, row);
        }
    }
    for (key, value) in top {
        if let Some(items) = value.as_array()
            && key != "frames"
            && items.len() == frame_count
            && items.iter().all(Value::is_number)
            && !builder.numbers.iter().any(|(k, _)| k == key)
        {
            for (row, item) in items.iter().enumerate() {
                builder.number(key, row, item.as_f64());
            }
        }
    }
    let (x_label, x) = match builder.numbers.iter().find(|(k, _)| k == "lambda") {
        Some((_, values)) if values.iter().all(Option::is_some) => (
            "lambda".to_owned(),
            values.iter().map(|v| v.unwrap_or(0.0)).collect(),
        ),
        _ => ("frame".to_owned(), (0..frame_count).map(|i| i as f64).collect()),
    };
    let numbers = number_columns(builder.numbers);
    let texts = builder
        .texts
        .into_iter()
        .map(|(key, values)| TextColumn { key, values })
        .collect();
    Table {
        x_label,
        x,
        numbers,
        texts,
        run: run_values(top),
    }
}

/// Rule 2: the iterate an entry `stage: S, iteration: k` shows, from `S_iterations[k]`.
fn add_iterate(builder: &mut Builder, top: &Map<String, Value>, entry: &Map<String, Value>, row: usize) {
    let (Some(stage), Some(k)) = (
        entry.get("stage").and_then(Value::as_str),
        entry.get("iteration").and_then(Value::as_u64),
    ) else {
        return;
    };
    let iterate = top
        .get(&format!("{stage}_iterations"))
        .and_then(Value::as_array)
        .and_then(|list| usize::try_from(k).ok().and_then(|k| list.get(k)))
        .and_then(Value::as_object);
    for (field, value) in iterate.into_iter().flatten() {
        if let Some(v) = value.as_f64() {
            builder.number(&format!("{field}.{stage}"), row, Some(v));
        }
    }
}

/// Greys for members that are neither a named method nor a vector's component, in their group's
/// order (the method palette would say "this is a method").
const GREYS: [Color; 4] = [
    [0.15, 0.15, 0.15, 1.0],
    [0.45, 0.45, 0.45, 1.0],
    [0.65, 0.65, 0.65, 1.0],
    [0.3, 0.3, 0.3, 1.0],
];

/// Groups, members and colours of the numeric columns (see [`NumberColumn::color`]).
fn number_columns(columns: Vec<(String, Vec<Option<f64>>)>) -> Vec<NumberColumn> {
    let split = |key: &str| key.rsplit_once('.').map(|(g, m)| (g.to_owned(), m.to_owned()));
    let components = |group: &str| {
        (columns.iter().filter_map(|(k, _)| split(k)))
            .filter(|(g, m)| g == group && m.parse::<usize>().is_ok())
            .count()
    };
    let mut out: Vec<NumberColumn> = Vec::with_capacity(columns.len());
    for (key, values) in &columns {
        let key = key.clone();
        let values = values.clone();
        let (group, member) = match key.rsplit_once('.') {
            Some((group, member)) => (group.to_owned(), member.to_owned()),
            None => (key.clone(), key.clone()),
        };
        let position = out.iter().filter(|c| c.group == group).count();
        let color = identity_color(&member)
            .or_else(|| component_color(&member, components(&group)))
            .unwrap_or(GREYS[position % GREYS.len()]);
        let swatch = key.split('.').find_map(identity_color).map(hex);
        out.push(NumberColumn {
            key,
            group,
            member,
            color: hex(color),
            swatch,
            values,
        });
    }
    out
}

/// The colour of component `member` (an index) of a vector of `components` numbers: the axis
/// colours x red, y green, z blue, after a quaternion's w (grey) when there are 4.
fn component_color(member: &str, components: usize) -> Option<Color> {
    let i: usize = member.parse().ok()?;
    match (components, i) {
        (4, 0) => Some(GREYS[1]),
        (4, i) => crate::draw::AXIS_COLORS.get(i - 1).copied(),
        (_, i) => crate::draw::AXIS_COLORS.get(i).copied(),
    }
}

/// Rule 4: the run's own numbers and words, and those one level down.
fn run_values(top: &Map<String, Value>) -> Vec<RunValue> {
    let scalar = |v: &Value| matches!(v, Value::Number(_) | Value::String(_) | Value::Bool(_));
    let mut run = Vec::new();
    for (key, value) in top {
        match value {
            v if scalar(v) => run.push(RunValue {
                key: key.clone(),
                value: v.clone(),
            }),
            Value::Object(map) => {
                for (inner, v) in map.iter().filter(|(_, v)| scalar(v)) {
                    run.push(RunValue {
                        key: format!("{key}.{inner}"),
                        value: v.clone(),
                    });
                }
            }
            _ => {}
        }
    }
    run
}

/// The display colour of a method, mean, solver or metric named `name` in manifests.
pub fn identity_color(name: &str) -> Option<Color> {
    if let Ok(method) = Method::from_str(name) {
        return Some(method.identity().color);
    }
    if name == "winding" || name == "long-way" {
        return Some(Method::Winding { turns: 1 }.identity().color);
    }
    if let Some(mean) = MeanMethod::all().into_iter().find(|m| m.name() == name) {
        return Some(mean.identity().color);
    }
    if let Ok(solver) = SolverKind::from_str(name) {
        return Some(solver.identity().color);
    }
    Metric::all()
        .into_iter()
        .find(|m| m.name() == name)
        .map(|m| m.identity().color)
}

/// `#rrggbb` of a colour with channels in [0, 1].
pub fn hex(color: Color) -> String {
    let byte = |c: f32| (c.clamp(0.0, 1.0) * 255.0).round() as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        byte(color[0]),
        byte(color[1]),
        byte(color[2])
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn find<'a>(table: &'a Table, key: &str) -> &'a NumberColumn {
        table
            .numbers
            .iter()
            .find(|c| c.key == key)
            .unwrap_or_else(|| panic!("no column {key}"))
    }

    #[test]
    fn frame_entries_become_columns_by_path() {
        let manifest = json!({
            "mode": "interp",
            "geodesic_angle": 1.5,
            "errors": {"slerp": 0.25, "list": [1, 2]},
            "frames": [
                {"index": 0, "lambda": 0.0, "speed": {"slerp": 2.0, "euler": null},
                 "ball": {"slerp": [0.1, 0.2, 0.3]}, "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
                 "locked": false},
                {"index": 1, "lambda": 1.0, "speed": {"slerp": 3.0, "euler": 4.0},
                 "ball": {"slerp": [0.4, 0.5, 0.6]}, "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
                 "locked": true, "stage": "late"}
            ]
        });
        let table = build(&manifest, 2);
        assert_eq!(table.x_label, "lambda");
        assert_eq!(table.x, vec![0.0, 1.0]);
        let keys: Vec<&str> = table.numbers.iter().map(|c| c.key.as_str()).collect();
        assert_eq!(
            keys,
            [
                "ball.slerp.0",
                "ball.slerp.1",
                "ball.slerp.2",
                "lambda",
                "speed.euler",
                "speed.slerp"
            ],
            "index and the matrix are left out; serde_json keeps keys sorted within an object"
        );
        assert_eq!(find(&table, "speed.euler").values, vec![None, Some(4.0)]);
        assert_eq!(find(&table, "ball.slerp.1").values, vec![Some(0.2), Some(0.5)]);
        let y = find(&table, "ball.slerp.1");
        assert_eq!(
            y.color,
            hex(crate::draw::AXIS_COLORS[1]),
            "components in axis colours"
        );
        assert_eq!(y.swatch, Some(hex(Method::Slerp.identity().color)));
        assert_eq!(find(&table, "lambda").swatch, None);
        let speed = find(&table, "speed.slerp");
        assert_eq!((speed.group.as_str(), speed.member.as_str()), ("speed", "slerp"));
        assert_eq!(speed.color, hex(Method::Slerp.identity().color));
        assert_eq!(
            find(&table, "speed.euler").color,
            hex(Method::Euler.identity().color)
        );
        assert_eq!(table.texts[0].key, "locked");
        assert_eq!(
            table.texts[0].values,
            vec![Some("false".into()), Some("true".into())]
        );
        assert_eq!(table.texts[1].values, vec![None, Some("late".into())]);
        let run: Vec<(&str, &Value)> = table.run.iter().map(|r| (r.key.as_str(), &r.value)).collect();
        assert_eq!(
            run,
            [
                ("errors.slerp", &json!(0.25)),
                ("geodesic_angle", &json!(1.5)),
                ("mode", &json!("interp"))
            ]
        );
    }

    #[test]
    fn iterates_and_per_frame_lists_join_the_rows_and_x_falls_back_to_the_frame() {
        let manifest = json!({
            "karcher_iterations": [{"error_deg": 3.0, "step_norm": 0.5, "rotation": [[1]]},
                                   {"error_deg": 2.0, "step_norm": 0.1, "rotation": [[1]]}],
            "frame_sweep_angles": [0.0, 0.5, 1.0],
            "frames": [{"index": 0, "stage": "direct"},
                       {"index": 1, "stage": "karcher", "iteration": 1},
                       {"index": 2, "stage": "karcher", "iteration": 0}]
        });
        let table = build(&manifest, 3);
        assert_eq!(table.x_label, "frame");
        assert_eq!(table.x, vec![0.0, 1.0, 2.0]);
        assert_eq!(
            find(&table, "error_deg.karcher").values,
            vec![None, Some(2.0), Some(3.0)]
        );
        let karcher = find(&table, "step_norm.karcher");
        assert_eq!(karcher.color, hex(MeanMethod::Karcher.identity().color));
        assert_eq!(karcher.values, vec![None, Some(0.1), Some(0.5)]);
        assert_eq!(
            find(&table, "frame_sweep_angles").values,
            vec![Some(0.0), Some(0.5), Some(1.0)]
        );
    }

    #[test]
    fn a_manifest_without_frame_entries_of_the_right_count_has_only_run_values() {
        let manifest = json!({"frames": [{"lambda": 0.0}], "distance": 2.0});
        let table = build(&manifest, 4);
        assert!(table.numbers.is_empty() && table.texts.is_empty());
        assert_eq!(table.x, vec![0.0, 1.0, 2.0, 3.0]);
        assert_eq!(table.run.len(), 1);
        assert_eq!(build(&json!(null), 1).run, vec![]);
    }

    #[test]
    fn names_of_every_kind_have_their_identity_colour() {
        assert_eq!(
            identity_color("newton"),
            Some(SolverKind::Newton.identity().color)
        );
        assert_eq!(
            identity_color("median"),
            Some(MeanMethod::Median.identity().color)
        );
        assert_eq!(
            identity_color("frobenius"),
            Some(Metric::Frobenius.identity().color)
        );
        assert_eq!(
            identity_color("winding"),
            Some(Method::Winding { turns: 3 }.identity().color)
        );
        assert_eq!(identity_color("0"), None);
        assert_eq!(hex([1.0, 0.5, 0.0, 1.0]), "#ff8000");
    }
}
