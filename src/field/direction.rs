//! Choosing the face's mesh-flow direction and turning each box (paper sections 4-5).

use super::cross::CrossField;
use super::frame::angle_of_cross;
use crate::error::{Error, Result};
use crate::face::{Face, ValidFace};
use crate::geom::mobb::{angle_mod, min_area_box, Mobb};
use crate::options::{DirectionMethod, Options};
use glam::DVec2;
use serde::Serialize;

/// A box whose five-sample average is shorter than this has no usable cross: the samples
/// disagree (a box straddling a singularity of the field) or the field is empty there.
pub const MIN_CONFIDENCE: f64 = 0.25;

/// What oriented a face or a box.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DirectionSource {
    /// The longer side of the minimum-area oriented bounding box of the outer loop.
    Mobb,
    /// The ground-truth cross field (Algorithm I).
    CrossField,
    /// The face's crash direction.
    User,
    /// The parameter axes (u, v).
    Uv,
}

impl std::fmt::Display for DirectionSource {
    /// The name used in the mesh file (`mobb`, `cross_field`, `user`, `uv`).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            DirectionSource::Mobb => "mobb",
            DirectionSource::CrossField => "cross_field",
            DirectionSource::User => "user",
            DirectionSource::Uv => "uv",
        })
    }
}

/// How the face's mesh flow was chosen: the mesh file's `direction` field.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DirectionReport {
    pub method: DirectionSource,
    /// The face axis for `mobb`, `user` and `uv`, from the u axis counter-clockwise, in
    /// [0, 90) degrees; `None` for `cross_field`, where each box has its own.
    pub angle_deg: Option<f64>,
    /// area(MOBB) / area(outer loop) (paper-notes item 1).
    pub area_ratio: Option<f64>,
    pub mobb_area: Option<f64>,
    pub loop_area: f64,
    /// The MOBB's own axis angle in [0, 90), reported whichever method won.
    pub mobb_angle_deg: Option<f64>,
    /// A_FT in force.
    pub area_factor: f64,
    /// Whether the MOBB passed area_ratio <= area_factor.
    pub mobb_trusted: bool,
    /// Elements of the background mesh, when the cross field was built.
    pub background_elements: Option<usize>,
    /// Why a lower-priority method was used, when one was.
    pub note: Option<String>,
}

/// How one box is turned.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BoxTurn {
    /// Angle of the box's sides from the u axis, counter-clockwise, in [0, 90) degrees.
    pub angle_deg: f64,
    pub source: DirectionSource,
    /// For the cross field: the length of the five-sample 4-theta average (1 when all five
    /// agree).
    pub confidence: Option<f64>,
}

/// The face's direction: a report plus what is needed to turn each box.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceDirection {
    pub report: DirectionReport,
    pub mobb: Option<Mobb>,
    field: Option<CrossField>,
}

impl FaceDirection {
    /// The cross field, when the face is oriented by it.
    pub fn field(&self) -> Option<&CrossField> {
        self.field.as_ref()
    }

    /// The mesh-flow angle at `p`, in radians (modulo 90 degrees): for a face oriented by
    /// the cross field, the local cross ([`CrossField::angle_at`]), and the parameter axes
    /// (0) where the field has none; otherwise the face axis of `report.angle_deg`. This is
    /// the reference the meshes are measured against (the mesher bench's alignment
    /// columns) and the direction the pipeline steers the residual mesher by.
    pub fn flow_angle_at(&self, p: DVec2) -> f64 {
        match &self.field {
            Some(field) => field.angle_at(p).unwrap_or(0.0),
            None => self.report.angle_deg.unwrap_or(0.0).to_radians(),
        }
    }

    /// The turn of the box of half side `half_side` centred at `center`: the face axis, or
    /// for the cross field the smallest rotation onto the four-corner-and-centre average
    /// (atan2, modulo 90: paper-notes items 6-7). A box whose samples give no usable cross
    /// (confidence below [`MIN_CONFIDENCE`], or no sample inside the face) keeps the
    /// parameter axes and says `uv`.
    pub fn box_angle(&self, center: DVec2, half_side: f64) -> BoxTurn {
        match (&self.field, self.report.angle_deg) {
            (Some(field), _) => {
                let s = field.box_sample(center, half_side);
                let confidence = s.average.length();
                if s.samples == 0 || confidence.is_nan() || confidence < MIN_CONFIDENCE {
                    BoxTurn {
                        angle_deg: 0.0,
                        source: DirectionSource::Uv,
                        confidence: Some(if confidence.is_finite() {
                            confidence
                        } else {
                            0.0
                        }),
                    }
                } else {
                    BoxTurn {
                        angle_deg: angle_mod(angle_of_cross(s.average).to_degrees(), 90.0),
                        source: DirectionSource::CrossField,
                        confidence: Some(confidence),
                    }
                }
            }
            (None, angle) => BoxTurn {
                angle_deg: angle.unwrap_or(0.0),
                source: self.report.method,
                confidence: None,
            },
        }
    }
}

/// The face's mesh-flow direction under `options`.
///
/// `DirectionMethod::Auto`: the face's crash direction when it has one; else the MOBB when
/// area(MOBB) / area(outer loop) <= `options.area_factor`; else the cross field; else (the
/// background mesh could not be made) the parameter axes, with the reason in `note`. A
/// forced method is used as asked, crash direction or not: the option is the more explicit
/// request. Forcing the cross field on a face where it cannot be built is an error.
pub fn face_direction(face: &Face, options: &Options) -> Result<FaceDirection> {
    let valid = face.validate(options.circle_tolerance)?;
    face_direction_of_valid(face, &valid, options)
}

/// [`face_direction`] for a face already validated (the pipeline validates once).
pub fn face_direction_of_valid(
    face: &Face,
    valid: &ValidFace,
    options: &Options,
) -> Result<FaceDirection> {
    if !(options.area_factor.is_finite() && options.area_factor > 0.0) {
        return Err(Error::InvalidOption {
            name: "area_factor",
            what: format!("must be finite and > 0, got {}", options.area_factor),
        });
    }
    let mobb = min_area_box(&face.outer);
    let loop_area = valid.outer_area;
    let area_ratio = mobb.map(|m| m.area / loop_area);
    let mobb_trusted = area_ratio.is_some_and(|r| r <= options.area_factor);
    let mut report = DirectionReport {
        method: DirectionSource::Uv,
        angle_deg: Some(0.0),
        area_ratio,
        mobb_area: mobb.map(|m| m.area),
        loop_area,
        mobb_angle_deg: mobb.map(|m| m.angle_deg()),
        area_factor: options.area_factor,
        mobb_trusted,
        background_elements: None,
        note: None,
    };
    let mut field = None;
    let use_mobb = |report: &mut DirectionReport| {
        report.method = DirectionSource::Mobb;
        report.angle_deg = report.mobb_angle_deg;
    };
    let build = |report: &mut DirectionReport| -> Result<CrossField> {
        let f = CrossField::build(&face.outer, face.element_size)?;
        report.method = DirectionSource::CrossField;
        report.angle_deg = None;
        report.background_elements = Some(f.mesh.elements.len());
        Ok(f)
    };
    match options.direction_method {
        DirectionMethod::Uv => {}
        DirectionMethod::Mobb => use_mobb(&mut report),
        DirectionMethod::CrossField => field = Some(build(&mut report)?),
        DirectionMethod::Auto => {
            if let Some(d) = face.crash_direction {
                report.method = DirectionSource::User;
                report.angle_deg = Some(angle_mod(d.y.atan2(d.x).to_degrees(), 90.0));
            } else if mobb_trusted {
                use_mobb(&mut report);
            } else {
                match build(&mut report) {
                    Ok(f) => field = Some(f),
                    Err(e) => report.note = Some(format!("no cross field: {e}")),
                }
            }
        }
    }
    Ok(FaceDirection {
        report,
        mobb,
        field,
    })
}
