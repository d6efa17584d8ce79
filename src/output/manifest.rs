//! `manifest.json` and other JSON output: pretty JSON written atomically, refusing non-finite numbers
//! (serde_json would silently write NaN and infinity as `null`), and rotation matrices as row-major
//! nested arrays (`m[row][col]`, the convention for matrices in files).

use super::write_atomic;
use crate::{Error, Result};
use nalgebra::{Matrix3, Rotation3};
use serde::Serialize;
use serde::ser::{self, Impossible};
use std::fmt;
use std::io::Write;
use std::path::Path;

/// The rows of a 3x3 matrix: `rows[i][j] = m[(i, j)]`, so `rows[i]` is the i-th row.
pub fn matrix_rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

/// The rows of a rotation matrix, as [`matrix_rows`]; column j is the image of basis vector e_j.
pub fn rotation_rows(r: &Rotation3<f64>) -> [[f64; 3]; 3] {
    matrix_rows(r.matrix())
}

/// The matrix whose rows are `rows`: the inverse of [`matrix_rows`], for reading manifests back.
pub fn matrix_from_rows(rows: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| rows[i][j])
}

/// Writes `value` to `path` as pretty JSON with a final newline, atomically (temporary file in the
/// same folder, then rename). A NaN or infinite number anywhere in `value` is refused with
/// [`Error::Input`] naming where it is (for example `frames[3].angular_speed.slerp`), and nothing is
/// written.
pub fn write_json_atomic(path: &Path, value: &impl Serialize) -> Result<()> {
    check_finite(value)?;
    write_atomic(path, |w| {
        serde_json::to_writer_pretty(&mut *w, value).map_err(|e| match e.io_error_kind() {
            // The disk, not the data: a full disk reads "No space left on device".
            Some(kind) => Error::io(path, std::io::Error::new(kind, e)),
            None => Error::env(format!("cannot serialize JSON for {}: {e}", path.display())),
        })?;
        w.write_all(b"\n").map_err(|e| Error::io(path, e))
    })
}

/// Checks that every floating-point number in `value` is finite; the error names the first one
/// that is not, by its JSON path (`$` is the root).
pub fn check_finite(value: &impl Serialize) -> Result<()> {
    value
        .serialize(FiniteCheck {
            path: "$".to_string(),
        })
        .map_err(|e| match e {
            CheckError::NonFinite { path, value } => Error::input(format!(
                "refusing to write JSON with a non-finite number: {path} = {value}; JSON has no NaN or \
             infinity (this is a bug in what computed it, or an input that makes it diverge)"
            )),
            CheckError::Custom(msg) => Error::input(format!("cannot serialize to JSON: {msg}")),
        })
}

/// Why [`FiniteCheck`] stopped.
#[derive(Debug)]
enum CheckError {
    NonFinite { path: String, value: f64 },
    Custom(String),
}

impl fmt::Display for CheckError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CheckError::NonFinite { path, value } => write!(f, "{path} = {value}"),
            CheckError::Custom(msg) => f.write_str(msg),
        }
    }
}

impl std::error::Error for CheckError {}

impl ser::Error for CheckError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        CheckError::Custom(msg.to_string())
    }
}

/// A serde serializer that writes nothing and only walks `value`, failing on the first non-finite
/// float; `path` is where in the document the current value sits.
struct FiniteCheck {
    path: String,
}

/// The walk inside a sequence, tuple, map or struct: `next_index` numbers sequence elements,
/// `key` remembers a map key until its value comes.
struct Compound {
    path: String,
    next_index: usize,
    key: Option<String>,
}

impl Compound {
    fn new(path: String) -> Self {
        Compound {
            path,
            next_index: 0,
            key: None,
        }
    }

    fn element<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), CheckError> {
        let path = format!("{}[{}]", self.path, self.next_index);
        self.next_index += 1;
        value.serialize(FiniteCheck { path })
    }

    fn field<T: ?Sized + Serialize>(&mut self, name: &str, value: &T) -> Result<(), CheckError> {
        value.serialize(FiniteCheck {
            path: format!("{}.{name}", self.path),
        })
    }
}

fn finite(path: String, value: f64) -> Result<(), CheckError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(CheckError::NonFinite { path, value })
    }
}

impl ser::Serializer for FiniteCheck {
    type Ok = ();
    type Error = CheckError;
    type SerializeSeq = Compound;
    type SerializeTuple = Compound;
    type SerializeTupleStruct = Compound;
    type SerializeTupleVariant = Compound;
    type SerializeMap = Compound;
    type SerializeStruct = Compound;
    type SerializeStructVariant = Compound;

    fn serialize_f32(self, v: f32) -> Result<(), CheckError> {
        finite(self.path, f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Result<(), CheckError> {
        finite(self.path, v)
    }
    fn serialize_bool(self, _: bool) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_i8(self, _: i8) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_i16(self, _: i16) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_i32(self, _: i32) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_i64(self, _: i64) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_i128(self, _: i128) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_u8(self, _: u8) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_u16(self, _: u16) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_u32(self, _: u32) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_u64(self, _: u64) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_u128(self, _: u128) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_char(self, _: char) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_str(self, _: &str) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_none(self) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_some<T: ?Sized + Serialize>(self, value: &T) -> Result<(), CheckError> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), CheckError> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), CheckError> {
        value.serialize(FiniteCheck {
            path: format!("{}.{variant}", self.path),
        })
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound, CheckError> {
        Ok(Compound::new(self.path))
    }
    fn serialize_tuple(self, _: usize) -> Result<Compound, CheckError> {
        Ok(Compound::new(self.path))
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Compound, CheckError> {
        Ok(Compound::new(self.path))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<Compound, CheckError> {
        Ok(Compound::new(format!("{}.{variant}", self.path)))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Compound, CheckError> {
        Ok(Compound::new(self.path))
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound, CheckError> {
        Ok(Compound::new(self.path))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<Compound, CheckError> {
        Ok(Compound::new(format!("{}.{variant}", self.path)))
    }
}

/// The sequence-like compounds (sequences, tuples, tuple structs and variants): each element is
/// checked under its index by [`Compound::element`].
macro_rules! element_compound {
    ($($trait:ident :: $method:ident),*) => {$(
        impl ser::$trait for Compound {
            type Ok = ();
            type Error = CheckError;
            fn $method<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), CheckError> {
                self.element(value)
            }
            fn end(self) -> Result<(), CheckError> {
                Ok(())
            }
        }
    )*};
}

element_compound!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

impl ser::SerializeMap for Compound {
    type Ok = ();
    type Error = CheckError;
    fn serialize_key<T: ?Sized + Serialize>(&mut self, key: &T) -> Result<(), CheckError> {
        self.key = Some(key.serialize(KeyName)?);
        Ok(())
    }
    fn serialize_value<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), CheckError> {
        let name = self.key.take().unwrap_or_else(|| "?".to_string());
        self.field(&name, value)
    }
    fn end(self) -> Result<(), CheckError> {
        Ok(())
    }
}

/// The struct-like compounds (structs and struct variants): each field is checked under its name
/// by [`Compound::field`].
macro_rules! field_compound {
    ($($trait:ident),*) => {$(
        impl ser::$trait for Compound {
            type Ok = ();
            type Error = CheckError;
            fn serialize_field<T: ?Sized + Serialize>(
                &mut self,
                key: &'static str,
                value: &T,
            ) -> Result<(), CheckError> {
                self.field(key, value)
            }
            fn end(self) -> Result<(), CheckError> {
                Ok(())
            }
        }
    )*};
}

field_compound!(SerializeStruct, SerializeStructVariant);

/// Serializer methods of [`KeyName`] for keys that are their own text (`to_string`).
macro_rules! key_as_text {
    ($($method:ident : $ty:ty),*) => {$(
        fn $method(self, v: $ty) -> Result<String, CheckError> {
            Ok(v.to_string())
        }
    )*};
}

/// Turns a map key into its text for the path; keys that are not strings or numbers are shown as
/// `?` (serde_json itself rejects them when writing).
struct KeyName;

impl ser::Serializer for KeyName {
    type Ok = String;
    type Error = CheckError;
    type SerializeSeq = Impossible<String, CheckError>;
    type SerializeTuple = Impossible<String, CheckError>;
    type SerializeTupleStruct = Impossible<String, CheckError>;
    type SerializeTupleVariant = Impossible<String, CheckError>;
    type SerializeMap = Impossible<String, CheckError>;
    type SerializeStruct = Impossible<String, CheckError>;
    type SerializeStructVariant = Impossible<String, CheckError>;

    key_as_text!(
        serialize_str: &str,
        serialize_char: char,
        serialize_bool: bool,
        serialize_i8: i8,
        serialize_i16: i16,
        serialize_i32: i32,
        serialize_i64: i64,
        serialize_u8: u8,
        serialize_u16: u16,
        serialize_u32: u32,
        serialize_u64: u64
    );
    fn serialize_f32(self, v: f32) -> Result<String, CheckError> {
        finite("a map key".to_string(), f64::from(v)).map(|()| v.to_string())
    }
    fn serialize_f64(self, v: f64) -> Result<String, CheckError> {
        finite("a map key".to_string(), v).map(|()| v.to_string())
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<String, CheckError> {
        Ok("?".to_string())
    }
    fn serialize_none(self) -> Result<String, CheckError> {
        Ok("?".to_string())
    }
    fn serialize_some<T: ?Sized + Serialize>(self, value: &T) -> Result<String, CheckError> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<String, CheckError> {
        Ok("?".to_string())
    }
    fn serialize_unit_struct(self, name: &'static str) -> Result<String, CheckError> {
        Ok(name.to_string())
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
    ) -> Result<String, CheckError> {
        Ok(variant.to_string())
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<String, CheckError> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: &T,
    ) -> Result<String, CheckError> {
        Ok(variant.to_string())
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, CheckError> {
        Err(CheckError::Custom(
            "a JSON map key must be a string or a number, not a list".into(),
        ))
    }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, CheckError> {
        Err(CheckError::Custom(
            "a JSON map key must be a string or a number, not a tuple".into(),
        ))
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, CheckError> {
        Err(CheckError::Custom(
            "a JSON map key must be a string or a number, not a tuple".into(),
        ))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, CheckError> {
        Err(CheckError::Custom(
            "a JSON map key must be a string or a number, not a tuple".into(),
        ))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, CheckError> {
        Err(CheckError::Custom(
            "a JSON map key must be a string or a number, not a map".into(),
        ))
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeStruct, CheckError> {
        Err(CheckError::Custom(
            "a JSON map key must be a string or a number, not a struct".into(),
        ))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, CheckError> {
        Err(CheckError::Custom(
            "a JSON map key must be a string or a number, not a struct".into(),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;
    use std::collections::BTreeMap;

    #[derive(Serialize)]
    struct Frame {
        lambda: f64,
        rotations: BTreeMap<String, [[f64; 3]; 3]>,
        speed: Option<f32>,
    }

    #[test]
    fn non_finite_numbers_are_refused_with_their_path() {
        let mut rotations = BTreeMap::new();
        let mut rows = rotation_rows(&Rotation3::identity());
        rows[1][2] = f64::NAN;
        rotations.insert("slerp".to_string(), rows);
        let frames = vec![
            Frame {
                lambda: 0.0,
                rotations: BTreeMap::new(),
                speed: Some(1.0),
            },
            Frame {
                lambda: 0.5,
                rotations,
                speed: None,
            },
        ];
        let err = check_finite(&frames).unwrap_err();
        assert!(
            err.to_string().contains("$[1].rotations.slerp[1][2] = NaN"),
            "{err}"
        );
        let inf = check_finite(&Frame {
            lambda: 1.0,
            rotations: BTreeMap::new(),
            speed: Some(f32::INFINITY),
        })
        .unwrap_err();
        assert!(inf.to_string().contains("$.speed = inf"), "{inf}");
    }

    /// Every compound kind of serde's data model names the non-finite number's place.
    #[test]
    fn tuple_structs_and_enum_variants_name_the_non_finite_number() {
        #[derive(Serialize)]
        struct Pair(f64, f64);
        #[derive(Serialize)]
        enum Shape {
            Tuple(f64, f64),
            Named { r: f64 },
        }
        let keyed: BTreeMap<i32, f64> = [(-7, f64::NAN)].into();
        let cases: [(Result<()>, &str); 5] = [
            (check_finite(&keyed), "$.-7 = NaN"),
            (check_finite(&Pair(1.0, f64::NAN)), "$[1] = NaN"),
            (check_finite(&(0.5, [1.0, f64::INFINITY])), "$[1][1] = inf"),
            (check_finite(&Shape::Tuple(0.0, f64::NAN)), "$.Tuple[1] = NaN"),
            (
                check_finite(&Shape::Named { r: f64::NEG_INFINITY }),
                "$.Named.r = -inf",
            ),
        ];
        for (result, expected) in cases {
            let err = result.unwrap_err().to_string();
            assert!(err.contains(expected), "{err} lacks {expected}");
        }
        assert!(check_finite(&(Pair(1.0, 2.0), Shape::Named { r: 3.0 }, Shape::Tuple(4.0, 5.0))).is_ok());
    }

    #[test]
    fn refused_json_writes_nothing_and_good_json_round_trips() {
        let dir = std::env::temp_dir().join(format!("so3anim-manifest-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("m.json");
        let _ = std::fs::remove_file(&path);
        assert!(write_json_atomic(&path, &[1.0, f64::NEG_INFINITY]).is_err());
        assert!(!path.exists());

        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), 0.3);
        write_json_atomic(&path, &rotation_rows(&r)).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.ends_with("]\n") && text.contains('\n'));
        let back: [[f64; 3]; 3] = serde_json::from_str(&text).unwrap();
        assert_eq!(matrix_from_rows(&back), *r.matrix());
        // Row-major: the first row of a rotation about z is (cos, -sin, 0).
        assert!((back[0][1] + 0.3f64.sin()).abs() < 1e-15);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
