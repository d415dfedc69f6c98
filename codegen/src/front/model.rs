//! The model file schema (TOML) and its validation.
//!
//! A model file is the single source of truth of a mechanism: its coordinates, parameters,
//! per-evaluation inputs, named definitions and bodies. Expressions are strings in Rust
//! expression syntax, parsed by [`crate::front::parse`].

use std::collections::{BTreeMap, BTreeSet};

use std::ops::Range;
use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use crate::error::{Location, ModelError};
use crate::ir::keywords::is_rust_keyword;

/// The reserved names of a moving base's six local coordinates (no model may declare them), with
/// their units and meaning.
pub const BASE_COORDINATES: [(&str, &str, &str); 6] = [
    ("base_x", "m", "translation of the base along its own x axis at the current instant"),
    ("base_y", "m", "translation of the base along its own y axis at the current instant"),
    ("base_z", "m", "translation of the base along its own z axis at the current instant"),
    ("base_rotation_x", "rad", "rotation of the base about its own x axis at the current instant"),
    ("base_rotation_y", "rad", "rotation of the base about its own y axis at the current instant"),
    ("base_rotation_z", "rad", "rotation of the base about its own z axis at the current instant"),
];

/// A whole model file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// Module name of the generated code (snake case).
    pub name: String,
    /// One paragraph on what the mechanism is; becomes the generated module's documentation.
    pub description: String,
    /// Gravity vector in the base frame (m/s²): three expressions.
    pub gravity: [Spanned<String>; 3],
    /// When true, the base frame moves in the world: six local base coordinates (translation
    /// along and rotation about the base axes at the current instant) are added and evaluated at
    /// zero, and a fixed-base variant without them is emitted beside the moving-base module.
    #[serde(default)]
    pub moving_base: bool,
    pub coordinates: Vec<CoordinateSpec>,
    #[serde(default)]
    pub parameters: Vec<ParameterSpec>,
    #[serde(default)]
    pub inputs: Vec<InputSpec>,
    #[serde(default)]
    pub definitions: BTreeMap<String, Spanned<String>>,
    /// Frames carried by the mechanism, in which bodies may be described.
    #[serde(default)]
    pub frames: Vec<FrameSpec>,
    pub bodies: Vec<BodySpec>,
}

/// A frame of reference carried by the mechanism (the slewing base's frame, say). A body
/// described in it gives its position, rotation and axis in this frame; the generator then forms
/// the body's motion from the frame's, as a Newton–Euler evaluation would.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameSpec {
    pub name: Spanned<String>,
    /// The frame this one is placed in, declared before it; the base frame when absent.
    pub parent: Option<Spanned<String>>,
    /// Origin in the parent frame (m); the parent's origin when absent.
    pub origin: Option<[Spanned<String>; 3]>,
    /// Orientation relative to the parent frame (the rotation parent ← frame, whose columns are
    /// the frame's axes in the parent), a product of elementary rotations such as `ry(-alpha)`;
    /// the parent's orientation when absent.
    pub rotation: Option<Spanned<String>>,
}

/// Whether a coordinate is driven by an actuator or prescribed by the operation; both are
/// Lagrangian coordinates and both have a generalized force in the output.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum CoordinateKind {
    Actuated,
    Prescribed,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoordinateSpec {
    pub name: Spanned<String>,
    pub kind: CoordinateKind,
    /// Unit of the coordinate (`rad` or `m`).
    pub unit: String,
    pub description: String,
}

/// A parameter's default value: a scalar or a vector of three.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(try_from = "RawParameterValue")]
pub enum ParameterValue {
    Scalar(f64),
    Vector([f64; 3]),
}

/// A parameter's value as written, before it is checked to be a number or three: anything else
/// is kept so that the error can say what was expected and what was found.
#[derive(Deserialize)]
#[serde(untagged)]
enum RawParameterValue {
    Scalar(f64),
    Numbers(Vec<f64>),
    Other(toml::Value),
}

impl TryFrom<RawParameterValue> for ParameterValue {
    type Error = String;

    fn try_from(raw: RawParameterValue) -> Result<ParameterValue, String> {
        match raw {
            RawParameterValue::Scalar(x) => Ok(ParameterValue::Scalar(x)),
            RawParameterValue::Numbers(v) => match <[f64; 3]>::try_from(v.as_slice()) {
                Ok(v) => Ok(ParameterValue::Vector(v)),
                Err(_) => Err(format!("expected a number or an array of three numbers, found an array of {} numbers", v.len())),
            },
            RawParameterValue::Other(v) => Err(format!("expected a number or an array of three numbers, found {} `{v}`", v.type_str())),
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterSpec {
    pub name: Spanned<String>,
    pub value: Spanned<ParameterValue>,
    pub unit: String,
    pub description: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputSpec {
    pub name: Spanned<String>,
    pub unit: String,
    pub description: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    pub name: Spanned<String>,
    /// The frame (of `frames`) the body's position, rotation and axis are given in; the base
    /// frame when absent.
    pub frame: Option<Spanned<String>>,
    /// Mass (kg); required.
    pub mass: Option<Spanned<String>>,
    /// Centre of mass in the body's `frame` (m).
    pub position: [Spanned<String>; 3],
    /// Orientation relative to the body's `frame`, a product of elementary rotations such as
    /// `rz(gamma) * ry(-alpha)`; the identity when absent.
    pub rotation: Option<Spanned<String>>,
    /// Central inertia of a full body, diagonal in its own frame (kg·m²).
    pub inertia_diagonal: Option<[Spanned<String>; 3]>,
    /// Transverse central inertia of a slender body about its axis (kg·m²); needs `axis`.
    pub slender_inertia: Option<Spanned<String>>,
    /// Unit axis direction of a slender body in the body's `frame`.
    pub axis: Option<[Spanned<String>; 3]>,
}

/// How a body's rotational kinetic energy is formed.
#[derive(Debug)]
pub enum Inertia<'a> {
    Point,
    Full(&'a [Spanned<String>; 3]),
    Slender { transverse: &'a Spanned<String>, axis: &'a [Spanned<String>; 3] },
}

impl BodySpec {
    pub fn inertia(&self, model: &LoadedModel) -> Result<Inertia<'_>, ModelError> {
        match (&self.inertia_diagonal, &self.slender_inertia, &self.axis) {
            (None, None, None) => Ok(Inertia::Point),
            (Some(diagonal), None, None) => Ok(Inertia::Full(diagonal)),
            (None, Some(transverse), Some(axis)) => Ok(Inertia::Slender { transverse, axis }),
            (None, Some(transverse), None) => Err(model.error_at(
                transverse.span(),
                format!("body `{}`", self.name.get_ref()),
                "a slender body needs `axis`, its unit direction in the base frame",
            )),
            (None, None, Some(axis)) => Err(model.error_at(
                axis[0].span(),
                format!("body `{}`", self.name.get_ref()),
                "`axis` belongs to a slender body: give `slender_inertia` too",
            )),
            (Some(diagonal), _, _) => Err(model.error_at(
                diagonal[0].span(),
                format!("body `{}`", self.name.get_ref()),
                "a body is either full (`inertia_diagonal`) or slender (`slender_inertia`), not both",
            )),
        }
    }
}

/// A model file with its source text, for error locations.
pub struct LoadedModel {
    pub path: String,
    pub source: String,
    pub file: ModelFile,
}

impl LoadedModel {
    /// Reads and checks a model file: schema, unique names, masses present, finite values.
    pub fn load(path: &Path) -> Result<LoadedModel, ModelError> {
        let display = path.display().to_string();
        let source = std::fs::read_to_string(path).map_err(|e| ModelError::io(&display, &e))?;
        LoadedModel::from_source(&display, source)
    }

    /// Like [`LoadedModel::load`] for a file already in memory; `path` names it in errors.
    pub fn from_source(path: &str, source: String) -> Result<LoadedModel, ModelError> {
        let file: ModelFile = toml::from_str(&source).map_err(|e| {
            let location = e.span().map(|span| Location::from_offset(&source, span.start));
            ModelError::schema(path, location, e.message())
        })?;
        let model = LoadedModel { path: path.to_owned(), source, file };
        model.validate()?;
        Ok(model)
    }

    pub fn error_at(&self, span: Range<usize>, context: String, message: impl Into<String>) -> ModelError {
        ModelError {
            file: self.path.clone(),
            location: Some(Location::from_offset(&self.source, span.start)),
            context,
            expression: None,
            message: message.into(),
        }
    }

    fn validate(&self) -> Result<(), ModelError> {
        let file = &self.file;
        if !is_identifier(&file.name) || file.name.chars().any(|c| c.is_ascii_uppercase()) {
            return Err(ModelError::schema(&self.path, None, format!("model name `{}` is not a snake-case identifier", file.name)));
        }
        self.check_names()?;
        if file.bodies.is_empty() {
            return Err(ModelError::schema(&self.path, None, "a model needs at least one body"));
        }
        let frames = self.check_frames()?;
        self.check_bodies(&frames)
    }

    /// Every name of the model's one namespace (coordinates and their rates, the moving base's
    /// coordinates, parameters, inputs, definitions) is an identifier, not reserved, declared
    /// once; parameter values are finite.
    fn check_names(&self) -> Result<(), ModelError> {
        let file = &self.file;
        let mut seen: BTreeMap<String, &'static str> = BTreeMap::new();
        let mut declare = |n: &String, span: Range<usize>, what: &'static str| -> Result<(), ModelError> {
            if !is_identifier(n) {
                return Err(self.error_at(span, format!("{what} `{n}`"), "not an identifier"));
            }
            if let Some(reason) = reserved(n) {
                return Err(self.error_at(span, format!("{what} `{n}`"), format!("`{n}` is reserved: {reason}")));
            }
            if let Some(previous) = seen.insert(n.clone(), what) {
                return Err(self.error_at(span, format!("{what} `{n}`"), format!("duplicate name: `{n}` is already declared as a {previous}")));
            }
            Ok(())
        };
        if file.coordinates.is_empty() {
            return Err(ModelError::schema(&self.path, None, "a model needs at least one coordinate"));
        }
        // Each coordinate's index is a constant named in upper case beside COORDINATES and
        // COORDINATE_COUNT: those names must differ too.
        let mut constants: BTreeMap<String, String> =
            ["COORDINATES", "COORDINATE_COUNT"].iter().map(|n| (n.to_string(), "the generated module's own".to_owned())).collect();
        for c in &file.coordinates {
            declare(c.name.get_ref(), c.name.span(), "coordinate")?;
            let constant = c.name.get_ref().to_uppercase();
            if let Some(other) = constants.insert(constant.clone(), format!("coordinate `{}`", c.name.get_ref())) {
                let message = format!("its index constant `{constant}` is also {other}'s: coordinate names must differ in upper case");
                return Err(self.error_at(c.name.span(), format!("coordinate `{}`", c.name.get_ref()), message));
            }
        }
        // Rates are named after their coordinate; the moving base adds its own coordinates.
        let base: Vec<String> =
            if file.moving_base { BASE_COORDINATES.iter().map(|(name, _, _)| (*name).to_owned()).collect() } else { Vec::new() };
        for name in &base {
            declare(name, 0..0, "base coordinate of the moving base")?;
        }
        for name in file.coordinates.iter().map(|c| c.name.get_ref()).chain(&base) {
            for suffix in ["_d", "_dd"] {
                let rate = format!("{name}{suffix}");
                let span = file.coordinates.iter().find(|c| c.name.get_ref() == name).map_or(0..0, |c| c.name.span());
                declare(&rate, span, "rate of a coordinate")?;
            }
        }
        for p in &file.parameters {
            declare(p.name.get_ref(), p.name.span(), "parameter")?;
            let values: Vec<f64> = match p.value.get_ref() {
                ParameterValue::Scalar(x) => vec![*x],
                ParameterValue::Vector(v) => v.to_vec(),
            };
            if let Some(bad) = values.iter().find(|x| !x.is_finite()) {
                return Err(self.error_at(p.value.span(), format!("parameter `{}`", p.name.get_ref()), format!("non-finite value {bad}")));
            }
        }
        for i in &file.inputs {
            declare(i.name.get_ref(), i.name.span(), "input")?;
        }
        for name in file.definitions.keys() {
            declare(name, file.definitions[name].span(), "definition")?;
        }
        Ok(())
    }

    /// Frames have identifier names other than `base`, once each, and parents declared before
    /// them; returns their names.
    fn check_frames(&self) -> Result<BTreeSet<String>, ModelError> {
        let mut frame_names = BTreeSet::new();
        for f in &self.file.frames {
            let name = f.name.get_ref();
            if !is_identifier(name) || name == "base" {
                return Err(self.error_at(f.name.span(), format!("frame `{name}`"), "not an identifier other than `base`"));
            }
            if let Some(parent) = &f.parent {
                if !frame_names.contains(parent.get_ref()) {
                    let message = format!("unknown parent frame `{}`: a parent is declared before its children", parent.get_ref());
                    return Err(self.error_at(parent.span(), format!("frame `{name}`"), message));
                }
            }
            if !frame_names.insert(name.clone()) {
                return Err(self.error_at(f.name.span(), format!("frame `{name}`"), "duplicate frame name"));
            }
        }
        Ok(frame_names)
    }

    /// Bodies are in declared frames, named once, have a mass and one kind of inertia.
    fn check_bodies(&self, frames: &BTreeSet<String>) -> Result<(), ModelError> {
        let mut body_names = BTreeSet::new();
        for b in &self.file.bodies {
            let context = || format!("body `{}`", b.name.get_ref());
            if let Some(frame) = &b.frame {
                if !frames.contains(frame.get_ref()) {
                    return Err(self.error_at(frame.span(), context(), format!("unknown frame `{}`", frame.get_ref())));
                }
            }
            if !body_names.insert(b.name.get_ref().clone()) {
                return Err(self.error_at(b.name.span(), context(), "duplicate body name"));
            }
            if b.mass.is_none() {
                return Err(self.error_at(b.name.span(), context(), "the body has no mass: give `mass`"));
            }
            b.inertia(self)?;
        }
        Ok(())
    }
}

/// Whether `s` is an ASCII identifier.
fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_') && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Why a name cannot be used in a model: a Rust keyword, or a name the emitted code uses itself.
fn reserved(name: &str) -> Option<&'static str> {
    const ARGUMENTS: [&str; 8] = ["d", "q", "qd", "qdd", "inputs", "parameters", "S", "f"];
    if is_rust_keyword(name) {
        Some("a Rust keyword")
    } else if ARGUMENTS.contains(&name) {
        Some("an argument name of the generated functions")
    } else {
        None
    }
}
